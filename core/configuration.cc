#include "core/configuration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "core/forward_kinematics.h"

namespace mocap {

namespace {

void CheckSize(const KinematicModel& model, const Eigen::VectorXd& x, int expected, const char* what) {
  MOCAP_CHECK(x.size() == expected,
              what << " of size " << x.size() << ", model '" << model.Name() << "' needs " << expected);
}

bool HasQuaternion(JointType type) { return type == JointType::kFree || type == JointType::kBall; }

// Where a joint's quaternion starts within its configuration block.
int QuaternionStart(JointType type) { return type == JointType::kFree ? 3 : 0; }

double WrapAngle(double angle_rad) { return std::remainder(angle_rad, 2 * std::numbers::pi); }

// The angle of the rotation between two unit quaternions, in [0, pi]: 2 acos |<a, b>|, written with atan2 so
// that it stays accurate near 0.
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return RotationVectorFromQuaternion(a.conjugate() * b).norm();
}

// The angle about unit_axis of the rotation about it nearest to q: the twist.
double TwistAngle(const Eigen::Quaterniond& q, const Eigen::Vector3d& unit_axis) {
  return WrapAngle(2 * std::atan2(q.vec().dot(unit_axis), q.w()));
}

Eigen::Quaterniond UniversalRotation(const Joint& joint, const std::array<double, 2>& angles) {
  return LocalRotationFromConfiguration(joint, angles.data());
}

// Block-coordinate ascent of |<q, R0(t0) R1(t1)>| from a start: each step is exact in one angle.
std::array<double, 2> RefineUniversal(const Joint& joint, const Eigen::Quaterniond& q,
                                      std::array<double, 2> t) {
  constexpr int kMaxIterations = 100;
  constexpr double kMinImprovementRad = 1e-15;
  double residual = AngleBetween(q, UniversalRotation(joint, t));
  for (int i = 0; i < kMaxIterations && residual > 0; ++i) {
    const Eigen::Quaterniond r1 = QuaternionFromAxisAngle<double>(joint.axes[1], t[1]);
    t[0] = TwistAngle(q * r1.conjugate(), joint.axes[0]);
    const Eigen::Quaterniond r0 = QuaternionFromAxisAngle<double>(joint.axes[0], t[0]);
    t[1] = TwistAngle(r0.conjugate() * q, joint.axes[1]);
    const double next = AngleBetween(q, UniversalRotation(joint, t));
    const bool improved = next < residual - kMinImprovementRad;
    residual = next;
    if (!improved) break;
  }
  return t;
}

// The universal joint's angles nearest to q (see the header).
std::array<double, 2> ProjectOntoUniversal(const Joint& joint, const Eigen::Quaterniond& q) {
  const Eigen::Vector3d& a0 = joint.axes[0];
  Eigen::Vector3d e1 = joint.axes[1] - joint.axes[1].dot(a0) * a0;
  std::array<std::array<double, 2>, 2> starts{};
  if (e1.norm() > 1e-9) {
    // Tait-Bryan angles in the basis (a0, e1, a0 x e1): M = Rx(t0) Ry(t1) Rz(t2), and its second branch.
    e1.normalize();
    Eigen::Matrix3d basis;
    basis << a0, e1, a0.cross(e1);
    const Eigen::Matrix3d m = basis.transpose() * q.toRotationMatrix() * basis;
    const double t0 = std::atan2(-m(1, 2), m(2, 2));
    const double t1 = std::atan2(m(0, 2), std::hypot(m(0, 0), m(0, 1)));
    starts[0] = {t0, t1};
    starts[1] = {WrapAngle(t0 + std::numbers::pi), WrapAngle(std::numbers::pi - t1)};
  } else {
    // Parallel axes: only the sum of the angles matters.
    starts[0] = {TwistAngle(q, a0), 0};
    starts[1] = starts[0];
  }
  std::array<double, 2> best{};
  double best_residual = std::numeric_limits<double>::infinity();
  for (const auto& start : starts) {
    const std::array<double, 2> t = RefineUniversal(joint, q, start);
    const double residual = AngleBetween(q, UniversalRotation(joint, t));
    if (residual < best_residual) {
      best_residual = residual;
      best = t;
    }
  }
  return best;
}

}  // namespace

Eigen::VectorXd Integrate(const KinematicModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  CheckSize(model, q, model.nq(), "configuration");
  CheckSize(model, v, model.nv(), "tangent vector");
  Eigen::VectorXd q_plus_v(model.nq());
  Integrate(model, q.data(), v.data(), q_plus_v.data());
  return q_plus_v;
}

Eigen::VectorXd Difference(const KinematicModel& model, const Eigen::VectorXd& q0,
                           const Eigen::VectorXd& q1) {
  CheckSize(model, q0, model.nq(), "configuration");
  CheckSize(model, q1, model.nq(), "configuration");
  Eigen::VectorXd v(model.nv());
  Difference(model, q0.data(), q1.data(), v.data());
  return v;
}

Eigen::VectorXd Neutral(const KinematicModel& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    if (HasQuaternion(joint.type))
      q[model.ConfigurationOffset(j) + QuaternionStart(joint.type) + 3] = 1;  // w.
    for (std::size_t i = 0; i < joint.coordinates.size(); ++i) {
      q[model.ConfigurationOffset(j) + static_cast<int>(i)] = joint.coordinates[i].default_value;
    }
  }
  return q;
}

void Normalize(const KinematicModel& model, Eigen::VectorXd* q) {
  CheckSize(model, *q, model.nq(), "configuration");
  for (int j = 0; j < model.NumJoints(); ++j) {
    const JointType type = model.joint(j).type;
    if (!HasQuaternion(type)) continue;
    auto quaternion = q->segment<4>(model.ConfigurationOffset(j) + QuaternionStart(type));
    const double norm = quaternion.norm();
    MOCAP_CHECK(std::isfinite(norm) && norm > 0, "joint '" << model.joint(j).name << "': quaternion of norm "
                                                           << norm << " cannot be normalised");
    quaternion /= norm;
  }
}

void MotionFrameFromConfiguration(const KinematicModel& model, const Eigen::VectorXd& q, int frame,
                                  Motion* motion) {
  CheckSize(model, q, model.nq(), "configuration");
  CheckMotionMatchesModel(model, *motion);
  for (int j = 0; j < model.NumJoints(); ++j) {
    motion->LocalRotation(frame, j) =
        LocalRotationFromConfiguration(model.joint(j), q.data() + model.ConfigurationOffset(j));
  }
  const Joint& root = model.joint(0);
  if (root.type == JointType::kCoordinate) {
    motion->RootPositionInWorld(frame) =
        ParentFromJoint<double>(root, root.offset_in_parent, q.data()).translation;
    return;
  }
  motion->RootPositionInWorld(frame) =
      root.type == JointType::kFree ? Eigen::Vector3d(q.head<3>()) : root.offset_in_parent;
}

double ConfigurationFromMotion::MaxResidualAngleRad() const {
  return residual_angle_rad.empty() ? 0
                                    : *std::max_element(residual_angle_rad.begin(), residual_angle_rad.end());
}

ConfigurationFromMotion ConfigurationFromMotionFrame(const KinematicModel& model, const Motion& motion,
                                                     int frame) {
  CheckMotionMatchesModel(model, motion);
  ConfigurationFromMotion out;
  out.q = Neutral(model);
  out.residual_angle_rad.assign(model.NumJoints(), 0);
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    const Eigen::Quaterniond rotation = motion.LocalRotation(frame, j).normalized();
    double* qj = out.q.data() + model.ConfigurationOffset(j);
    switch (joint.type) {
      case JointType::kFree:
        Eigen::Map<Eigen::Vector3d>{qj} = motion.RootPositionInWorld(frame);
        Eigen::Map<Eigen::Quaterniond>{qj + 3} = rotation;
        break;
      case JointType::kBall:
        Eigen::Map<Eigen::Quaterniond>{qj} = rotation;
        break;
      case JointType::kHinge:
        qj[0] = TwistAngle(rotation, joint.axes[0]);
        break;
      case JointType::kUniversal: {
        const std::array<double, 2> angles = ProjectOntoUniversal(joint, rotation);
        qj[0] = angles[0];
        qj[1] = angles[1];
        break;
      }
      case JointType::kFixed:
        break;
      case JointType::kCoordinate:
        MOCAP_CHECK(false, "joint '" << joint.name
                                     << "': a coordinate joint's coordinates cannot be projected "
                                        "from a motion frame");
    }
    out.residual_angle_rad[j] = AngleBetween(LocalRotationFromConfiguration(joint, qj), rotation);
  }
  if (model.joint(0).type != JointType::kFree) {
    out.root_position_residual_m =
        (motion.RootPositionInWorld(frame) - model.joint(0).offset_in_parent).norm();
  }
  return out;
}

}  // namespace mocap
