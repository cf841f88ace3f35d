// tests/core/test_chains.h — small kinematic models and random poses for the configuration and forward
// kinematics tests.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/kinematic_model.h"
#include "tests/testing/model_builders.h"

namespace mocap::testing {

// A tree with every joint type and non-identity rest rotations: a free pelvis; a ball shoulder carrying an
// upper arm, a hinge elbow (about z), a universal wrist (about x, then z) and a fixed hand; and a ball neck.
// Markers are placed off the joint axes so that a pose is determined by them (3 on the pelvis, 2 on each
// moving segment, 1 on the hand).
inline KinematicModel EveryJointTypeChain() {
  std::vector<Joint> joints(6);
  joints[0] = MakeJoint("pelvis", -1, JointType::kFree, {0, 1, 0});
  joints[0].rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 0)));
  joints[1] = MakeJoint("shoulder", 0, JointType::kBall, {0.15, 0.35, 0.02});
  joints[1].rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(0, 0, 1)));
  joints[2] = MakeJoint("elbow", 1, JointType::kHinge, {0.3, 0, 0});
  joints[2].axes = {Eigen::Vector3d::UnitZ()};
  joints[3] = MakeJoint("wrist", 2, JointType::kUniversal, {0.25, 0, 0});
  joints[3].axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()};
  joints[3].rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 0, 0)));
  joints[4] = MakeJoint("hand", 3, JointType::kFixed, {0.08, 0, 0});
  joints[5] = MakeJoint("neck", 0, JointType::kBall, {0, 0.5, -0.02});
  std::vector<Marker> markers = {
      {"LASI", 0, {0.12, 0, 0.1}},    {"RASI", 0, {-0.12, 0, 0.1}},   {"SACR", 0, {0, 0.02, -0.1}},
      {"UPA1", 1, {0.15, 0.04, 0}},   {"UPA2", 1, {0.2, 0, 0.04}},    {"FRM1", 2, {0.12, 0.03, 0}},
      {"FRM2", 2, {0.2, 0, -0.03}},   {"WRA", 3, {0.02, 0.03, 0.02}}, {"WRB", 3, {0.03, -0.02, 0.03}},
      {"FIN", 4, {0.05, 0.01, 0.02}}, {"HEAD1", 5, {0.05, 0.15, 0}},  {"HEAD2", 5, {-0.04, 0.12, 0.06}},
  };
  return KinematicModel("every-joint-type", joints, markers);
}

// A model of one joint of the given type as its root (a fixed base unless free), with one marker.
inline KinematicModel SingleJoint(JointType type) {
  Joint joint = MakeJoint("j", -1, type, {0.1, -0.2, 0.3});
  if (type == JointType::kHinge) joint.axes = {Eigen::Vector3d(1, 2, 2) / 3};
  if (type == JointType::kUniversal) joint.axes = {Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0.6, 0.8)};
  return KinematicModel("single", {joint}, {{"M", 0, {0.2, 0.1, -0.1}}});
}

// A uniformly random unit quaternion.
inline Eigen::Quaterniond RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector4d c(normal(rng), normal(rng), normal(rng), normal(rng));
  c.normalize();
  return Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
}

// A random configuration of model: uniform rotations, angles uniform in (-max_angle_rad, max_angle_rad), a
// root position within 1 m of the origin.
inline Eigen::VectorXd RandomConfiguration(const KinematicModel& model, std::mt19937& rng,
                                           double max_angle_rad = 3.0) {
  std::uniform_real_distribution<double> angle(-max_angle_rad, max_angle_rad), position(-1, 1);
  Eigen::VectorXd q(model.nq());
  for (int j = 0; j < model.NumJoints(); ++j) {
    double* qj = q.data() + model.ConfigurationOffset(j);
    switch (model.joint(j).type) {
      case JointType::kFree:
        for (int i = 0; i < 3; ++i) qj[i] = position(rng);
        Eigen::Map<Eigen::Quaterniond>{qj + 3} = RandomRotation(rng);
        break;
      case JointType::kBall:
        Eigen::Map<Eigen::Quaterniond>{qj} = RandomRotation(rng);
        break;
      case JointType::kUniversal:
        qj[1] = angle(rng);
        [[fallthrough]];
      case JointType::kHinge:
        qj[0] = angle(rng);
        break;
      case JointType::kCoordinate:
        for (std::size_t i = 0; i < model.joint(j).coordinates.size(); ++i) qj[i] = angle(rng);
        break;
      case JointType::kFixed:
        break;
    }
  }
  return q;
}

// A random tangent vector: every component uniform in (-max_rad, max_rad) (metres for a free joint's linear
// part); a rotation of the vector then turns by at most sqrt(3) max_rad.
inline Eigen::VectorXd RandomTangent(const KinematicModel& model, std::mt19937& rng, double max_rad) {
  std::uniform_real_distribution<double> component(-max_rad, max_rad);
  Eigen::VectorXd v(model.nv());
  for (int i = 0; i < model.nv(); ++i) v[i] = component(rng);
  return v;
}

inline constexpr JointType kEveryJointType[] = {JointType::kFree, JointType::kBall, JointType::kHinge,
                                                JointType::kUniversal, JointType::kFixed};

}  // namespace mocap::testing
