#include "sim/procedural_motions.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/units.h"

namespace mocap::sim {

namespace {

Eigen::Quaterniond Rx(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kRadPerDeg, Eigen::Vector3d::UnitX()));
}
Eigen::Quaterniond Ry(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kRadPerDeg, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond Rz(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kRadPerDeg, Eigen::Vector3d::UnitZ()));
}

// sin^2 bump over u in [0, 1]: 0 -> 1 -> 0 with zero slope at both ends.
double Bump(double u) {
  if (u <= 0 || u >= 1) return 0;
  const double s = std::sin(std::numbers::pi * u);
  return s * s;
}
// 0 -> 1 over u in [0, 1] with zero slope at both ends.
double SmoothStep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}
// Gaussian bump centred on c with width w on the unit circle of the gait phase.
double PhaseBump(double p, double c, double w) {
  double d = std::fmod(p - c, 1.0);
  if (d < 0) d += 1;
  if (d > 0.5) d -= 1;
  return std::exp(-(d / w) * (d / w));
}

// Sets one frame's joint rotations by anatomical angle, for the full-body conventions of the header.
class Pose {
 public:
  Pose(const KinematicModel& model, Motion* motion, int frame)
      : model_(model), motion_(motion), frame_(frame) {}

  void Root(const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation) {
    motion_->RootPositionInWorld(frame_) = position;
    motion_->LocalRotation(frame_, 0) = rotation;
  }
  // side: +1 left, -1 right.
  void Hip(int side, double flex, double abd = 0, double internal_rot = 0) {
    Set(Side(side, "hip"), Rx(-flex) * Rz(side * abd) * Ry(-side * internal_rot));
  }
  void Knee(int side, double flex) { Hinge(Side(side, "knee"), flex); }
  void Ankle(int side, double dorsi) { Universal(Side(side, "ankle"), dorsi, 0); }
  void Toes(int side, double ext) { Hinge(Side(side, "toes"), ext); }
  void Shoulder(int side, double flex, double abd = 0, double internal_rot = 0) {
    Set(Side(side, "shoulder"), Rx(-flex) * Rz(side * abd) * Ry(-side * internal_rot));
  }
  void Elbow(int side, double flex) { Hinge(Side(side, "elbow"), flex); }
  // Trunk joints: flexion forward, lateral bend to the left, twist to the left (chest turns to face +x).
  void Spine(const char* joint, double flex, double left_bend = 0, double left_twist = 0) {
    Set(joint, Rx(flex) * Rz(-left_bend) * Ry(left_twist));
  }

 private:
  static std::string Side(int side, const char* name) { return std::string(side > 0 ? "l_" : "r_") + name; }
  int Index(const std::string& name) const {
    const auto j = model_.JointIndex(name);
    MOCAP_CHECK(j.has_value(),
                "procedural motions need joint '" << name << "', model '" << model_.Name() << "' has none");
    return *j;
  }
  void Set(const std::string& name, const Eigen::Quaterniond& q) {
    motion_->LocalRotation(frame_, Index(name)) = q;
  }
  void Hinge(const std::string& name, double deg) {
    const int j = Index(name);
    MOCAP_CHECK(model_.joint(j).type == JointType::kHinge, "joint '" << name << "' must be a hinge");
    motion_->LocalRotation(frame_, j) =
        QuaternionFromAxisAngle<double>(model_.joint(j).axes[0], deg * kRadPerDeg);
  }
  void Universal(const std::string& name, double deg0, double deg1) {
    const int j = Index(name);
    const Joint& joint = model_.joint(j);
    if (joint.type == JointType::kUniversal) {
      motion_->LocalRotation(frame_, j) = QuaternionFromAxisAngle<double>(joint.axes[0], deg0 * kRadPerDeg) *
                                          QuaternionFromAxisAngle<double>(joint.axes[1], deg1 * kRadPerDeg);
    } else if (joint.type == JointType::kHinge) {
      Hinge(name, deg0);
    } else {
      motion_->LocalRotation(frame_, j) = Rx(-deg0);
    }
  }

  const KinematicModel& model_;
  Motion* motion_;
  int frame_;
};

void Neutral(Pose& pose, double arm_abduction_deg) {
  for (int side : {1, -1}) {
    pose.Shoulder(side, 0, arm_abduction_deg);
    pose.Elbow(side, 8);
  }
}

// Builds a motion of duration_s by calling set(pose, t) per frame on a neutral pose, then PlaceOnFloor.
Motion Generate(const KinematicModel& model, double duration_s, double frame_rate_hz,
                const std::function<void(Pose&, double, double*)>& set, bool plant_feet = true) {
  MOCAP_CHECK(frame_rate_hz > 0, "frame rate must be positive");
  MOCAP_CHECK(duration_s > 0 && std::isfinite(duration_s),
              "motion duration must be positive, got " << duration_s);
  const int n = std::max(1, static_cast<int>(std::lround(duration_s * frame_rate_hz)) + 1);
  Motion motion(model.JointNames(), n, frame_rate_hz);
  std::vector<double> flight(n, 0.0);
  for (int f = 0; f < n; ++f) {
    Pose pose(model, &motion, f);
    Neutral(pose, 5);
    set(pose, f / frame_rate_hz, &flight[f]);
  }
  PlaceOnFloor(model, &motion, flight, plant_feet);
  return motion;
}

void CheckCount(int count, const char* what) {
  MOCAP_CHECK(count >= 1, what << " must be at least 1, got " << count);
}
void CheckPeriod(double period_s) {
  MOCAP_CHECK(period_s > 0.05, "period_s must exceed 0.05 s, got " << period_s);
}

// The lowest point of the body in a pose: of its capsules' surfaces, or of its joints when it has none.
double LowestPointY(const KinematicModel& model, const std::vector<Rigid3d>& poses) {
  double lowest = std::numeric_limits<double>::infinity();
  bool any_capsule = false;
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (const auto& c = model.joint(j).capsule) {
      any_capsule = true;
      lowest = std::min({lowest, (poses[j] * c->from_in_segment).y() - c->radius_m,
                         (poses[j] * c->to_in_segment).y() - c->radius_m});
    }
  }
  if (!any_capsule) {
    for (const Rigid3d& p : poses) lowest = std::min(lowest, p.translation.y());
  }
  return lowest;
}

}  // namespace

double LowestRestPointY(const KinematicModel& model) {
  const Motion rest(model.JointNames(), 1, 1.0);
  return LowestPointY(model, SegmentPosesInWorld(model, rest, 0));
}

void PlaceOnFloor(const KinematicModel& model, Motion* motion, const std::vector<double>& flight_m,
                  bool plant_feet) {
  CheckMotionMatchesModel(model, *motion);
  MOCAP_CHECK(flight_m.empty() || static_cast<int>(flight_m.size()) == motion->NumFrames(),
              "flight_m needs one value per frame");
  const auto left = model.JointIndex("l_ankle"), right = model.JointIndex("r_ankle");
  plant_feet = plant_feet && left && right;
  std::vector<Rigid3d> poses(model.NumJoints());
  Eigen::Vector3d support_at_start = Eigen::Vector3d::Zero();
  for (int f = 0; f < motion->NumFrames(); ++f) {
    SegmentPosesInWorld<double>(model, motion->RootPositionInWorld(f), motion->FrameRotations(f),
                                poses.data());
    const double lowest = LowestPointY(model, poses);
    Eigen::Vector3d shift(0, -lowest + (flight_m.empty() ? 0.0 : flight_m[f]), 0);
    if (plant_feet) {
      const Eigen::Vector3d& l = poses[*left].translation;
      const Eigen::Vector3d& r = poses[*right].translation;
      // Weight of the lower ankle: 1 when it is 3 cm or more below the other, 0.5 when level.
      const double w_left =
          0.5 + 0.5 * SmoothStep((r.y() - l.y()) / 0.03) - 0.5 * SmoothStep((l.y() - r.y()) / 0.03);
      const Eigen::Vector3d support = w_left * l + (1 - w_left) * r;
      if (f == 0) support_at_start = support;
      shift.x() = support_at_start.x() - support.x();
      shift.z() = support_at_start.z() - support.z();
    }
    motion->RootPositionInWorld(f) += shift;
  }
}

Motion StaticPose(const KinematicModel& model, const StaticOptions& options, double frame_rate_hz) {
  return Generate(model, options.duration_s, frame_rate_hz,
                  [&](Pose& pose, double, double*) { Neutral(pose, options.arm_abduction_deg); });
}

Motion Walk(const KinematicModel& model, const WalkOptions& o, double frame_rate_hz) {
  CheckCount(o.num_steps, "num_steps");
  MOCAP_CHECK(o.speed_m_s > 0 && o.speed_m_s < 4, "walking speed_m_s must be in (0, 4), got " << o.speed_m_s);
  MOCAP_CHECK(o.cadence_steps_per_min >= 30 && o.cadence_steps_per_min <= 200,
              "cadence_steps_per_min must be in [30, 200], got " << o.cadence_steps_per_min);
  const double step_s = 60.0 / o.cadence_steps_per_min;
  const double step_length_m = o.speed_m_s * step_s;
  // Leg length from the model: hip to ankle at rest.
  const Motion rest(model.JointNames(), 1, 1.0);
  const auto hip = model.JointIndex("l_hip"), ankle = model.JointIndex("l_ankle");
  MOCAP_CHECK(hip && ankle, "walking needs joints l_hip and l_ankle");
  const std::vector<Eigen::Vector3d> joints = JointPositionsInWorld(model, rest, 0);
  const double leg_m = (joints[*hip] - joints[*ankle]).norm();
  MOCAP_CHECK(step_length_m < 1.6 * leg_m, "step length " << step_length_m
                                                          << " m (speed / cadence) is too long for a "
                                                          << leg_m << " m leg");
  // Step length ~ 2 L sin(R / 2) for a hip flexion range R.
  const double hip_range_deg = 2 * std::asin(std::min(0.95, step_length_m / (2 * leg_m))) / kRadPerDeg;
  const double duration_s = o.num_steps * step_s;
  const double path_m = o.speed_m_s * duration_s;
  const Eigen::Quaterniond heading = Ry(o.heading_deg);
  const Eigen::Vector3d start =
      Eigen::Vector3d(o.centre_x_m, 0, o.centre_z_m) - heading * Eigen::Vector3d(0, 0, path_m / 2);
  Motion motion = Generate(
      model, duration_s, frame_rate_hz,
      [&](Pose& pose, double t, double*) {
        const double p = t / (2 * step_s);  // Stride phase of the right leg; 0 = right heel strike.
        for (int side : {-1, 1}) {
          const double q = side < 0 ? p : p + 0.5;
          const double c = std::cos(2 * std::numbers::pi * q);
          pose.Hip(side, 5 + 0.5 * hip_range_deg * c, 3);
          pose.Knee(side, 3 + o.stance_knee_flexion_deg * PhaseBump(q, 0.15, 0.07) +
                              o.knee_swing_flexion_deg * PhaseBump(q, 0.72, 0.11));
          pose.Ankle(side, 2 + 10 * PhaseBump(q, 0.42, 0.12) - 20 * PhaseBump(q, 0.62, 0.06));
          pose.Toes(side, 25 * PhaseBump(q, 0.58, 0.05));
          // The arm swings with the opposite leg.
          pose.Shoulder(side, -o.arm_swing_deg * c, 6);
          pose.Elbow(side, 15 + 0.5 * o.arm_swing_deg * (1 - c));
        }
        const double yaw = o.pelvis_rotation_deg * std::cos(2 * std::numbers::pi * p);
        pose.Spine("lumbar", o.trunk_lean_deg, 0, -0.6 * yaw);
        pose.Spine("thorax", 0, 0, -0.8 * yaw);
        const Eigen::Vector3d along =
            heading *
            Eigen::Vector3d(o.lateral_sway_m * std::sin(2 * std::numbers::pi * p), 0, o.speed_m_s * t);
        pose.Root(start + along, heading * Ry(yaw));
      },
      /*plant_feet=*/false);
  return motion;
}

Motion Hops(const KinematicModel& model, const HopsOptions& o, double frame_rate_hz) {
  CheckCount(o.num_hops, "num_hops");
  CheckPeriod(o.period_s);
  return Generate(model, o.num_hops * o.period_s, frame_rate_hz, [&](Pose& pose, double t, double* flight) {
    const double u = std::fmod(t / o.period_s, 1.0);
    // Crouch before take-off [0, 0.35), flight [0.35, 0.75), landing crouch [0.75, 1).
    const double crouch = u < 0.35 ? Bump(u / 0.35) : (u >= 0.75 ? Bump((u - 0.75) / 0.25) : 0);
    const double air = (u >= 0.35 && u < 0.75) ? Bump((u - 0.35) / 0.4) : 0;
    const double k = o.crouch_knee_flexion_deg * crouch;
    for (int side : {1, -1}) {
      pose.Hip(side, 0.8 * k, 2);
      pose.Knee(side, k);
      pose.Ankle(side, 0.4 * k - 20 * air);
      pose.Shoulder(side, -20 * crouch + 40 * air, 8);
    }
    pose.Root({0, 0, 0}, Rx(0.2 * k));
    *flight = o.height_m * (u >= 0.35 && u < 0.75 ? 4 * ((u - 0.35) / 0.4) * (1 - (u - 0.35) / 0.4) : 0);
  });
}

Motion JumpingJacks(const KinematicModel& model, const JumpingJacksOptions& o, double frame_rate_hz) {
  CheckCount(o.count, "count");
  CheckPeriod(o.period_s);
  return Generate(model, o.count * o.period_s, frame_rate_hz, [&](Pose& pose, double t, double* flight) {
    const double u = std::fmod(t / o.period_s, 1.0);
    // Jump out during [0, 0.2), hold open, jump in during [0.5, 0.7).
    const double open = u < 0.5 ? SmoothStep(u / 0.2) : 1 - SmoothStep((u - 0.5) / 0.2);
    for (int side : {1, -1}) {
      pose.Hip(side, 0, o.leg_abduction_deg * open);
      pose.Ankle(side, 0);
      pose.Shoulder(side, 0, 5 + (o.arm_abduction_deg - 5) * open);
      pose.Elbow(side, 10);
    }
    *flight = o.hop_height_m * (u < 0.2 ? Bump(u / 0.2) : (u >= 0.5 && u < 0.7) ? Bump((u - 0.5) / 0.2) : 0);
  });
}

Motion StepsInPlace(const KinematicModel& model, const StepsInPlaceOptions& o, double frame_rate_hz) {
  CheckCount(o.count, "count");
  CheckPeriod(o.period_s);
  return Generate(model, o.count * o.period_s, frame_rate_hz, [&](Pose& pose, double t, double*) {
    const int step = std::min(o.count - 1, static_cast<int>(t / o.period_s));
    const double lift = Bump(t / o.period_s - step);
    const int side = step % 2 == 0 ? -1 : 1;  // Right first.
    pose.Hip(side, o.hip_flexion_deg * lift);
    pose.Knee(side, o.knee_flexion_deg * lift);
    pose.Ankle(side, -10 * lift);
    pose.Shoulder(-side, o.arm_swing_deg * lift, 6);
    pose.Shoulder(side, -o.arm_swing_deg * lift, 6);
  });
}

Motion Squats(const KinematicModel& model, const SquatsOptions& o, double frame_rate_hz) {
  CheckCount(o.count, "count");
  CheckPeriod(o.period_s);
  MOCAP_CHECK(o.depth >= 0 && o.depth <= 1.2, "squat depth must be in [0, 1.2], got " << o.depth);
  return Generate(model, o.count * o.period_s, frame_rate_hz, [&](Pose& pose, double t, double*) {
    const double d = o.depth * Bump(std::fmod(t / o.period_s, 1.0));
    // Pelvis tilted forward 30 d, which turns the thighs back by as much: hip flexion 110 d puts the thighs
    // 80 d forward of vertical; knee 100 d leaves the shanks 20 d forward, and ankle dorsiflexion 20 d keeps
    // the feet flat.
    for (int side : {1, -1}) {
      pose.Hip(side, 110 * d, 8 * d);
      pose.Knee(side, 100 * d);
      pose.Ankle(side, 20 * d);
      pose.Shoulder(side, o.arm_flexion_deg * d, 5);
    }
    pose.Spine("lumbar", -10 * d);
    pose.Root({0, 0, 0}, Rx(30 * d));
  });
}

Motion KneeToElbow(const KinematicModel& model, const KneeToElbowOptions& o, double frame_rate_hz) {
  CheckCount(o.count, "count");
  CheckPeriod(o.period_s);
  return Generate(model, o.count * o.period_s, frame_rate_hz, [&](Pose& pose, double t, double*) {
    const int rep = std::min(o.count - 1, static_cast<int>(t / o.period_s));
    const double a = Bump(t / o.period_s - rep);
    const int knee_side = rep % 2 == 0 ? -1 : 1;  // Right knee first, to the left elbow.
    const int elbow_side = -knee_side;
    pose.Hip(knee_side, o.hip_flexion_deg * a);
    pose.Knee(knee_side, 90 * a);
    pose.Ankle(knee_side, -10 * a);
    // Hands behind the head; the trunk bends and twists the elbow towards the knee.
    for (int side : {1, -1}) {
      pose.Shoulder(side, 40, 100);
      pose.Elbow(side, 130);
    }
    pose.Shoulder(elbow_side, 40 + 30 * a, 100 - 40 * a);
    pose.Spine("lumbar", o.trunk_flexion_deg * a, 0, knee_side * 0.5 * o.trunk_twist_deg * a);
    pose.Spine("thorax", 0.5 * o.trunk_flexion_deg * a, 0, knee_side * 0.5 * o.trunk_twist_deg * a);
  });
}

Motion ArmCircles(const KinematicModel& model, const ArmCirclesOptions& o, double frame_rate_hz) {
  MOCAP_CHECK(o.forward >= 0 && o.backward >= 0 && o.forward + o.backward >= 1,
              "arm circles need at least one circle");
  CheckPeriod(o.period_s);
  const double forward_s = o.forward * o.period_s;
  const double backward_s = o.backward * o.period_s;
  // Circle angle with zero speed at the start and end of each direction: theta = 2 pi n (s - sin(2 pi s) / 2
  // pi).
  auto angle = [](double s, int n) {
    return 360.0 * n * (s - std::sin(2 * std::numbers::pi * s) / (2 * std::numbers::pi));
  };
  return Generate(model, forward_s + backward_s, frame_rate_hz, [&](Pose& pose, double t, double*) {
    const double theta = t < forward_s ? angle(t / forward_s, o.forward)
                                       : -angle((t - forward_s) / std::max(backward_s, 1e-9), o.backward);
    for (int side : {1, -1}) {
      pose.Shoulder(side, theta, o.arm_abduction_deg);
      pose.Elbow(side, 5);
    }
  });
}

Motion Sequence(const std::vector<Motion>& parts, double blend_s) {
  MOCAP_CHECK(!parts.empty(), "a sequence needs at least one part");
  MOCAP_CHECK(blend_s >= 0, "blend_s must not be negative");
  const double rate = parts.front().FrameRateHz();
  int total = 0;
  const int blend = static_cast<int>(std::lround(blend_s * rate));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    MOCAP_CHECK(parts[i].JointNames() == parts.front().JointNames(), "sequence parts must share the model");
    MOCAP_CHECK(parts[i].FrameRateHz() == rate, "sequence parts must share the frame rate");
    total += parts[i].NumFrames() + (i > 0 ? blend : 0);
  }
  Motion out(parts.front().JointNames(), total, rate);
  const int nj = out.NumJoints();
  int f = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Motion& part = parts[i];
    if (i > 0) {
      const int last = f - 1;
      // Continue horizontally from where the previous part ended.
      const Eigen::Vector3d start = part.RootPositionInWorld(0);
      offset = out.RootPositionInWorld(last) - start;
      offset.y() = 0;
      for (int b = 1; b <= blend; ++b, ++f) {
        const double s = SmoothStep(static_cast<double>(b) / (blend + 1));
        out.RootPositionInWorld(f) = (1 - s) * out.RootPositionInWorld(last) + s * (start + offset);
        for (int j = 0; j < nj; ++j) {
          out.LocalRotation(f, j) =
              out.LocalRotation(last, j).slerp(s, part.LocalRotation(0, j)).normalized();
        }
      }
    }
    for (int k = 0; k < part.NumFrames(); ++k, ++f) {
      out.RootPositionInWorld(f) = part.RootPositionInWorld(k) + offset;
      for (int j = 0; j < nj; ++j) out.LocalRotation(f, j) = part.LocalRotation(k, j);
    }
  }
  return out;
}

}  // namespace mocap::sim
