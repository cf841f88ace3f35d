#include "core/model_parameters.h"

#include <cmath>
#include <random>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "tests/core/marker_residuals.h"
#include "tests/core/test_chains.h"

namespace mocap {
namespace {

using testing::EveryJointTypeChain;
using testing::MarkerCost;
using testing::MarkerResiduals;

TEST(ModelParameters, FromModelAndBackIsTheModel) {
  const KinematicModel model = EveryJointTypeChain();
  ModelParameters<double> parameters = ModelParameters<double>::FromModel(model);
  ASSERT_TRUE(parameters.Fits(model));
  EXPECT_EQ(parameters.offset_in_parent[2], model.joint(2).offset_in_parent);
  EXPECT_EQ(parameters.offset_in_segment[5], model.marker(5).offset_in_segment);
  parameters.offset_in_parent[3].x() = 0.27;
  parameters.offset_in_segment[9] = {0.06, 0, 0};
  const KinematicModel changed = ModelWithParameters(model, parameters);
  EXPECT_EQ(changed.joint(3).offset_in_parent, Eigen::Vector3d(0.27, 0, 0));
  EXPECT_EQ(changed.marker(9).offset_in_segment, Eigen::Vector3d(0.06, 0, 0));
  EXPECT_EQ(changed.joint(3).axes, model.joint(3).axes);
  EXPECT_EQ(changed.MarkerNames(), model.MarkerNames());
}

TEST(ModelParameters, ModelWithParametersRejectsWrongSizesAndNonFiniteOffsets) {
  const KinematicModel model = EveryJointTypeChain();
  ModelParameters<double> parameters = ModelParameters<double>::FromModel(model);
  parameters.offset_in_segment.pop_back();
  EXPECT_FALSE(parameters.Fits(model));
  EXPECT_THROW(ModelWithParameters(model, parameters), std::invalid_argument);
  parameters = ModelParameters<double>::FromModel(model);
  parameters.offset_in_parent[1].y() = std::nan("");
  EXPECT_THROW(ModelWithParameters(model, parameters), std::invalid_argument);
}

// Subject calibration in miniature: from noise-free markers over several poses, one Ceres problem estimates
// every frame's configuration together with the shoulder's and the wrist's segment offsets and the finger
// marker's offset, started 2 to 3 cm off. The truth is the only zero of the cost: the shoulder and wrist are
// centres of rotation that the varied poses pin down, and the finger marker sits on a segment that the wrist
// markers and the wrist centre fix.
TEST(ModelParameters, SubjectCalibrationRecoversSegmentAndMarkerOffsets) {
  const KinematicModel truth = EveryJointTypeChain();
  const int shoulder = *truth.JointIndex("shoulder"), wrist = *truth.JointIndex("wrist");
  const int finger = *truth.MarkerIndex("FIN");
  ModelParameters<double> start = ModelParameters<double>::FromModel(truth);
  start.offset_in_parent[shoulder] += Eigen::Vector3d(0.02, -0.01, 0.015);
  start.offset_in_parent[wrist] *= 1.1;  // A forearm 2.5 cm too long.
  start.offset_in_segment[finger] += Eigen::Vector3d(-0.01, 0.02, 0.01);
  const KinematicModel nominal = ModelWithParameters(truth, start);

  constexpr int kNumFrames = 6;
  std::mt19937 rng(31);
  std::vector<Eigen::VectorXd> true_q, q;
  ceres::Problem problem;
  Eigen::Vector3d shoulder_offset = start.offset_in_parent[shoulder];
  Eigen::Vector3d wrist_offset = start.offset_in_parent[wrist];
  Eigen::Vector3d finger_offset = start.offset_in_segment[finger];
  true_q.reserve(kNumFrames);
  q.reserve(kNumFrames);  // The blocks point into these vectors: no reallocation.
  for (int f = 0; f < kNumFrames; ++f) {
    true_q.push_back(testing::RandomConfiguration(truth, rng, 1.5));
    q.push_back(Integrate(truth, true_q[f], testing::RandomTangent(truth, rng, 0.1)));  // An IK start.
    auto* cost = new MarkerCost(
        new MarkerResiduals(nominal, MarkerPositionsInWorld(truth, SegmentPosesInWorld(truth, true_q[f])),
                            {shoulder, wrist}, {finger}));
    std::vector<double*> blocks = testing::AddConfigurationBlocks(nominal, q[f].data(), cost);
    for (double* offset : {shoulder_offset.data(), wrist_offset.data(), finger_offset.data()}) {
      cost->AddParameterBlock(3);
      blocks.push_back(offset);
    }
    cost->SetNumResiduals(3 * nominal.NumMarkers());
    problem.AddResidualBlock(cost, nullptr, blocks);
    testing::SetConfigurationManifolds(nominal, q[f].data(), &problem);
  }
  const ceres::Solver::Summary summary = testing::SolveNoiseFree(&problem);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();

  // Noise-free: the solve ends at the truth up to the stopping tolerances (relative steps of 1e-14) and the
  // conditioning of a 6-frame problem whose shortest lever arm is 2 cm: 1e-9 leaves several orders of margin
  // over the ~1e-14 a well-conditioned solve reaches, and is far below the 2 cm start.
  constexpr double kMaxOffsetErrorM = 1e-9;
  constexpr double kMaxJointErrorRad = 1e-9;
  EXPECT_LT((shoulder_offset - truth.joint(shoulder).offset_in_parent).norm(), kMaxOffsetErrorM);
  EXPECT_LT((wrist_offset - truth.joint(wrist).offset_in_parent).norm(), kMaxOffsetErrorM);
  EXPECT_LT((finger_offset - truth.marker(finger).offset_in_segment).norm(), kMaxOffsetErrorM);
  for (int f = 0; f < kNumFrames; ++f) {
    EXPECT_LT(Difference(truth, true_q[f], q[f]).lpNorm<Eigen::Infinity>(), kMaxJointErrorRad) << f;
  }
}

}  // namespace
}  // namespace mocap
