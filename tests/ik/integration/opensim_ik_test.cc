// Inverse kinematics of OpenSim's gait2354 subject01 walk with OpenSim's own scaled model and IK setup
// (../shared/data/ik/opensim-gait2354), against OpenSim's result (subject01_walk1_ik.mot, 0.4-1.6 s): the
// issue's acceptance for the same model.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "core/io/mot.h"
#include "core/io/osim.h"
#include "core/io/trc.h"
#include "ik/inverse_kinematics.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

TEST(OpenSimIk, Subject01WalkMatchesOpenSimsCoordinates) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(setup, "ik/opensim-gait2354/subject01_Setup_IK.xml");
  MOCAP_TEST_DATA_PATH(mot_path, "ik/opensim-gait2354/OutputReference/subject01_walk1_ik.mot");
  MOCAP_TEST_DATA_PATH(trc_path, "ik/opensim-gait2354/subject01_walk1.trc");
  const KinematicModel model = ApplyOsimIkSetup(ReadOsimModel(osim), setup);
  const MotTable reference = ReadMot(mot_path);
  const TrcFile trc = ReadTrc(trc_path);
  ASSERT_TRUE(reference.in_degrees);
  // The reference's frames (time x DataRate: the TRC's Time column is rounded), as a take of their own.
  std::vector<int> frames;
  for (const std::vector<double>& row : reference.rows)
    frames.push_back(static_cast<int>(std::lround(row[0] * trc.markers.FrameRateHz())));
  MarkerTrajectories walk(trc.markers.MarkerNames(), static_cast<int>(frames.size()),
                          trc.markers.FrameRateHz());
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (int m = 0; m < walk.NumMarkers(); ++m)
      if (const auto& s = trc.markers.At(frames[k], m)) walk.Set(static_cast<int>(k), m, *s);
  InverseKinematicsOptions options;
  // OpenSim's problem: weighted least squares of the task markers plus the coordinate tasks, no robust loss,
  // no prior, nothing left out.
  options.rest_prior_sd_rad = 0;
  options.max_marker_jump_m = 0;
  options.solver.robust_scale_m = 0;
  options.solver.outlier_distance_m = 0;
  const InverseKinematics ik = SolveInverseKinematics(model, walk, options);
  ASSERT_TRUE(ik.summary.IsUsable()) << ik.summary.message;
  std::printf("%s", ik.summary.BriefReport().c_str());
  double worst_rotational_deg = 0, worst_translational_m = 0;
  std::string worst;
  for (std::size_t c = 1; c < reference.columns.size(); ++c) {
    const auto ref = model.FindCoordinate(reference.columns[c]);
    ASSERT_TRUE(ref.has_value()) << reference.columns[c];
    const bool rotational =
        model.joint(ref->joint).coordinates[ref->index].kind == CoordinateKind::kRotational;
    double sum = 0;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double ours = ik.q[k][ref->q_index] * (rotational ? 180 / std::numbers::pi : 1);
      const double d = ours - reference.rows[k][c];
      sum += d * d;
    }
    const double rms = std::sqrt(sum / frames.size());
    std::printf("  %s %.4f %s\n", reference.columns[c].c_str(), rms, rotational ? "deg" : "m");
    if (rotational && rms > worst_rotational_deg) worst_rotational_deg = rms, worst = reference.columns[c];
    if (!rotational) worst_translational_m = std::max(worst_translational_m, rms);
  }
  std::printf("worst rotational coordinate %s %.3f deg RMS; pelvis translations within %.2f mm RMS\n",
              worst.c_str(), worst_rotational_deg, worst_translational_m * 1e3);
  // The bounds: 1 deg RMS per rotational coordinate, 2 mm for the pelvis translations (measured:
  // 0.036 deg at worst, lumbar rotation, and 0.01 mm: the same minimum to OpenSim's convergence tolerance).
  EXPECT_LT(worst_rotational_deg, 1.0);
  EXPECT_LT(worst_translational_m, 2e-3);
}

}  // namespace
}  // namespace mocap
