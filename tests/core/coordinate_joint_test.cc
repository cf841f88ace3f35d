// The coordinate-driven joint (OpenSim's CustomJoint) in forward kinematics, the configuration space and the
// model file.
#include <random>
#include <stdexcept>

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "core/kinematic_model.h"

namespace mocap {
namespace {

// Compositions of a few rotations and offsets of order 1 m: rounding stays below 1e-14 m.
constexpr double kExactTolM = 1e-12;
// Central differences with step 1e-6 on functions whose third derivatives are of order 1 to 10:
// truncation ~1e-11, rounding ~1e-10.
constexpr double kJointFiniteDifferenceTol = 1e-8;

double KneeSlide(double angle) { return 0.002 - 0.004 * angle + 0.001 * angle * angle * angle; }

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix4d Homogeneous(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r;
  m.topRightCorner<3, 1>() = t;
  return m;
}

TransformAxis Axis(const Eigen::Vector3d& axis, CoordinateFunction f) {
  return {axis.normalized(), std::move(f)};
}

// A pelvis-like root (tilt about z, list about x, rotation about y, three translations) on an offset ground
// frame, and a knee whose translation along x follows its angle through a spline, with parent and child
// offset frames and an oblique abduction coupled linearly to the angle.
KinematicModel TwoSegments() {
  Joint root;
  root.name = "pelvis";
  root.type = JointType::kCoordinate;
  root.offset_in_parent = {0.05, 0.0, -0.1};
  root.rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
  for (const char* name : {"tilt", "list", "rotation"}) root.coordinates.push_back({name});
  for (const char* name : {"tx", "ty", "tz"}) {
    root.coordinates.push_back({name, CoordinateKind::kTranslational, name[1] == 'y' ? 0.95 : 0.0, {-5, 5}});
  }
  root.transform = {Axis({0, 0, 1}, CoordinateFunction::Linear(0, 1, 0)),
                    Axis({1, 0, 0}, CoordinateFunction::Linear(1, 1, 0)),
                    Axis({0, 1, 0}, CoordinateFunction::Linear(2, 1, 0)),
                    Axis({1, 0, 0}, CoordinateFunction::Linear(3, 1, 0)),
                    Axis({0, 1, 0}, CoordinateFunction::Linear(4, 1, 0)),
                    Axis({0, 0, 1}, CoordinateFunction::Linear(5, 1, 0))};
  Joint knee;
  knee.name = "tibia";
  knee.parent = 0;
  knee.type = JointType::kCoordinate;
  knee.offset_in_parent = {0.0, -0.4, 0.08};
  knee.rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()));
  knee.coordinates = {{"knee_angle", CoordinateKind::kRotational, 0.0, {-2.1, 0.2}, true, false}};
  std::vector<double> x = {-2.2, -1.5, -0.9, -0.3, 0.2, 0.6}, y;
  for (double v : x) y.push_back(KneeSlide(v));
  knee.transform = {Axis({0, 0, 1}, CoordinateFunction::Linear(0, 1, 0)),
                    Axis({1, 0.2, 0}, CoordinateFunction::Linear(0, 0.1, 0.05)),
                    Axis({0, 1, 0}, CoordinateFunction::Constant(0.03)),
                    Axis({1, 0, 0}, CoordinateFunction::Spline(0, x, y)),
                    Axis({0, 1, 0}, CoordinateFunction::Constant(-0.02)),
                    Axis({0, 0, 1}, CoordinateFunction::Constant(0))};
  knee.segment_from_child_frame = Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized())), {0.01, 0.02, -0.03});
  std::vector<Marker> markers = {{"ASIS", 0, {0.02, 0.03, 0.13}}, {"ANKLE", 1, {0.005, -0.38, 0.04}}};
  return KinematicModel("two", {root, knee}, markers);
}

// The same transforms as 4x4 matrices, written out from the joint's definition.
Eigen::Vector3d AnkleClosedForm(const Eigen::VectorXd& q) {
  const Eigen::Matrix4d world_from_pelvis =
      Homogeneous(Rot(Eigen::Vector3d::UnitY(), 0.2), {0.05, 0.0, -0.1}) *
      Homogeneous(Rot(Eigen::Vector3d::UnitZ(), q[0]) * Rot(Eigen::Vector3d::UnitX(), q[1]) *
                      Rot(Eigen::Vector3d::UnitY(), q[2]),
                  {q[3], q[4], q[5]});
  const double a = q[6];
  const Eigen::Matrix4d pelvis_from_child_frame =
      Homogeneous(Rot(Eigen::Vector3d::UnitX(), -0.1), {0.0, -0.4, 0.08}) *
      Homogeneous(Rot(Eigen::Vector3d::UnitZ(), a) * Rot(Eigen::Vector3d(1, 0.2, 0), 0.1 * a + 0.05) *
                      Rot(Eigen::Vector3d::UnitY(), 0.03),
                  {KneeSlide(a), -0.02, 0});
  const Eigen::Matrix4d tibia_from_child_frame =
      Homogeneous(Rot(Eigen::Vector3d(1, 1, 0), 0.3), {0.01, 0.02, -0.03});
  const Eigen::Vector4d ankle(0.005, -0.38, 0.04, 1);
  return (world_from_pelvis * pelvis_from_child_frame * tibia_from_child_frame.inverse() * ankle).head<3>();
}

Eigen::VectorXd SomePose() {
  Eigen::VectorXd q(7);
  q << 0.1, -0.2, 0.3, 0.5, 0.9, -0.4, -0.7;
  return q;
}

TEST(CoordinateJoint, SizesFollowTheCoordinates) {
  const KinematicModel model = TwoSegments();
  EXPECT_EQ(model.nq(), 7);
  EXPECT_EQ(model.nv(), 7);
  EXPECT_EQ(ConfigurationSize(model.joint(1)), 1);
  EXPECT_EQ(model.ConfigurationOffset(1), 6);
  EXPECT_THROW(ConfigurationSize(JointType::kCoordinate), std::invalid_argument);
  const auto ref = model.FindCoordinate("knee_angle");
  ASSERT_TRUE(ref.has_value());
  EXPECT_EQ(ref->joint, 1);
  EXPECT_EQ(ref->q_index, 6);
  EXPECT_FALSE(model.FindCoordinate("nothing").has_value());
  EXPECT_EQ(model.CoordinateNames(),
            (std::vector<std::string>{"tilt", "list", "rotation", "tx", "ty", "tz", "knee_angle"}));
  // Neutral: coordinates at their defaults (ty = 0.95).
  const Eigen::VectorXd neutral = Neutral(model);
  EXPECT_EQ(neutral[4], 0.95);
  EXPECT_EQ(neutral.norm(), 0.95);
}

TEST(CoordinateJoint, ForwardKinematicsMatchesClosedForm) {
  const KinematicModel model = TwoSegments();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.5, 0.8);  // Inside and outside the knee's knots.
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = angle(rng);
    const std::vector<Rigid3d> poses = SegmentPosesInWorld(model, q);
    const Eigen::Vector3d ankle = MarkerPositionsInWorld(model, poses)[1];
    // The spline reproduces the cubic KneeSlide only within its knots (beyond them it is a line).
    if (q[6] < -2.2 || q[6] > 0.6) continue;
    EXPECT_LT((ankle - AnkleClosedForm(q)).norm(), kExactTolM) << trial;
  }
}

TEST(CoordinateJoint, JetJacobianMatchesFiniteDifferences) {
  const KinematicModel model = TwoSegments();
  using Jet = ceres::Jet<double, 7>;
  for (double knee : {-2.5, -1.2, 0.0, 0.7}) {  // Extrapolated below, inside, inside, extrapolated above.
    Eigen::VectorXd q = SomePose();
    q[6] = knee;
    std::vector<Jet> qj(7);
    for (int i = 0; i < 7; ++i) qj[i] = Jet(q[i], i);
    std::vector<Rigid3<Jet>> poses(model.NumJoints());
    ForwardKinematics<Jet>(model, qj.data(), poses.data());
    const Eigen::Matrix<Jet, 3, 1> ankle = MarkerPositionInWorld<Jet>(model, 1, poses.data());
    for (int i = 0; i < 7; ++i) {
      constexpr double kStep = 1e-6;
      Eigen::VectorXd qa = q, qb = q;
      qa[i] += kStep;
      qb[i] -= kStep;
      const Eigen::Vector3d derivative = (MarkerPositionsInWorld(model, SegmentPosesInWorld(model, qa))[1] -
                                          MarkerPositionsInWorld(model, SegmentPosesInWorld(model, qb))[1]) /
                                         (2 * kStep);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(ankle[k].v[i], derivative[k], kJointFiniteDifferenceTol) << knee << " " << i;
    }
  }
}

TEST(CoordinateJoint, IntegrateAndDifferenceAddCoordinates) {
  const KinematicModel model = TwoSegments();
  const Eigen::VectorXd q = SomePose();
  Eigen::VectorXd v(7);
  v << 0.01, 0.02, -0.03, 0.1, 0.2, 0.3, -0.5;
  EXPECT_LT((Integrate(model, q, v) - (q + v)).norm(), kExactTolM);
  EXPECT_LT((Difference(model, q, q + v) - v).norm(), kExactTolM);
  double out = 0;
  EXPECT_THROW(IntegrateJoint(JointType::kCoordinate, &q[6], &v[6], &out), std::invalid_argument);
}

// A Motion frame holds a coordinate root exactly (its rotation and position) and the rotation of a non-root
// coordinate joint.
TEST(CoordinateJoint, MotionFrameHoldsTheRootAndRotations) {
  const KinematicModel model = TwoSegments();
  const Eigen::VectorXd q = SomePose();
  Motion motion(model.JointNames(), 1, 60);
  MotionFrameFromConfiguration(model, q, 0, &motion);
  const std::vector<Rigid3d> from_q = SegmentPosesInWorld(model, q);
  const std::vector<Rigid3d> from_motion = SegmentPosesInWorld(model, motion, 0);
  EXPECT_LT((from_q[0].translation - from_motion[0].translation).norm(), kExactTolM);
  for (int j = 0; j < 2; ++j)
    EXPECT_LT(from_q[j].rotation.angularDistance(from_motion[j].rotation), 1e-12) << j;
  EXPECT_THROW(ConfigurationFromMotionFrame(model, motion, 0), std::invalid_argument);
}

TEST(CoordinateJoint, ModelValidationNamesTheJoint) {
  KinematicModel good = TwoSegments();
  std::vector<Joint> joints = good.joints();
  joints[1].transform[3].function = CoordinateFunction::Linear(3, 1, 0);  // The knee has one coordinate.
  EXPECT_THAT([&] { KinematicModel("bad", joints); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("'tibia'")));
  joints = good.joints();
  joints[1].coordinates[0].name = "tilt";  // Used by the root already.
  EXPECT_THROW(KinematicModel("bad", joints), std::invalid_argument);
  joints = good.joints();
  joints[1].transform.pop_back();
  EXPECT_THROW(KinematicModel("bad", joints), std::invalid_argument);
  EXPECT_THROW(good.WithCoordinateTasks({{"no_such"}}), std::invalid_argument);
}

TEST(CoordinateJoint, ModelJsonRoundTrip) {
  const KinematicModel model =
      TwoSegments().WithCoordinateTasks({{"knee_angle", 100, CoordinateTask::Target::kManualValue, -0.2},
                                         {"tilt", 5, CoordinateTask::Target::kDefaultValue, 0}});
  const nlohmann::json json = ModelToJson(model);
  const KinematicModel back = ModelFromJson(json, "model.json");
  EXPECT_EQ(ModelToJson(back), json);
  ASSERT_EQ(back.coordinate_tasks().size(), 2u);
  EXPECT_EQ(back.coordinate_tasks()[0].target, CoordinateTask::Target::kManualValue);
  EXPECT_EQ(back.coordinate_tasks()[0].value, -0.2);
  EXPECT_TRUE(back.joint(1).coordinates[0].clamped);
  EXPECT_EQ(back.joint(1).transform[3].function, model.joint(1).transform[3].function);
  const Eigen::VectorXd q = SomePose();
  const auto a = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
  const auto b = MarkerPositionsInWorld(back, SegmentPosesInWorld(back, q));
  for (int i = 0; i < model.NumMarkers(); ++i) EXPECT_LT((a[i] - b[i]).norm(), kExactTolM) << i;
}

TEST(CoordinateJoint, ModelJsonErrorsNameThePath) {
  nlohmann::json json = ModelToJson(TwoSegments());
  json["joints"][1]["transform"][3]["function"]["coordinate"] = "elbow";
  EXPECT_THAT(
      [&] { ModelFromJson(json, "m.json"); },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("joints[1].transform[3].function.coordinate")));
  json = ModelToJson(TwoSegments());
  json["joints"][1]["transform"][3]["function"]["x"] = {0.0, 0.0, 1.0};
  json["joints"][1]["transform"][3]["function"]["y"] = {0.0, 0.0, 1.0};
  EXPECT_THAT([&] { ModelFromJson(json, "m.json"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("increase")));
}

}  // namespace
}  // namespace mocap
