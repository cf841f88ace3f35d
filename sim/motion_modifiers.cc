#include "sim/motion_modifiers.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/units.h"
#include "sim/procedural_motions.h"

namespace mocap::sim {

namespace {}  // namespace

void TimeWarpOptions::Check() const {
  MOCAP_CHECK(duration_ratio > 0.1 && duration_ratio < 10,
              "duration_ratio must be in (0.1, 10), got " << duration_ratio);
  MOCAP_CHECK(wiggle >= 0 && wiggle < 1, "wiggle must be in [0, 1) for a monotone warp, got " << wiggle);
  MOCAP_CHECK(cycles >= 1, "cycles must be at least 1, got " << cycles);
}

Motion SampleMotion(const Motion& a, const std::vector<double>& a_frames) {
  MOCAP_CHECK(a.NumFrames() >= 1, "cannot sample an empty motion");
  Motion out(a.JointNames(), static_cast<int>(a_frames.size()), a.FrameRateHz());
  const int last = a.NumFrames() - 1;
  for (int b = 0; b < out.NumFrames(); ++b) {
    const double x = std::clamp(a_frames[b], 0.0, static_cast<double>(last));
    const int f0 = std::min(static_cast<int>(std::floor(x)), last);
    const int f1 = std::min(f0 + 1, last);
    const double s = x - f0;
    out.RootPositionInWorld(b) = (1 - s) * a.RootPositionInWorld(f0) + s * a.RootPositionInWorld(f1);
    for (int j = 0; j < a.NumJoints(); ++j) {
      out.LocalRotation(b, j) = a.LocalRotation(f0, j).slerp(s, a.LocalRotation(f1, j)).normalized();
    }
  }
  return out;
}

WarpedMotion TimeWarp(const Motion& a, const TimeWarpOptions& options) {
  options.Check();
  MOCAP_CHECK(a.NumFrames() >= 2, "a time warp needs at least two frames");
  const int nb = static_cast<int>(std::lround((a.NumFrames() - 1) * options.duration_ratio)) + 1;
  WarpedMotion warped;
  const double k = options.cycles;
  for (int b = 0; b < nb; ++b) {
    const double u = static_cast<double>(b) / (nb - 1);
    const double g = u + options.wiggle * std::sin(2 * std::numbers::pi * k * u) / (2 * std::numbers::pi * k);
    warped.a_frame.push_back((a.NumFrames() - 1) * std::clamp(g, 0.0, 1.0));
  }
  warped.a_frame.back() = a.NumFrames() - 1;  // Exactly the last frame (sin(2 pi k) is not exactly 0).
  warped.motion = SampleMotion(a, warped.a_frame);
  return warped;
}

Motion RotateTranslate(const Motion& motion, double yaw_deg, const Eigen::Vector3d& translation_m) {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitY()));
  Motion out = motion;
  for (int f = 0; f < out.NumFrames(); ++f) {
    out.RootPositionInWorld(f) = r * motion.RootPositionInWorld(f) + translation_m;
    out.LocalRotation(f, 0) = (r * motion.LocalRotation(f, 0)).normalized();
  }
  return out;
}

KinematicModel ScaleModel(const KinematicModel& model, double scale) {
  MOCAP_CHECK(scale > 0 && std::isfinite(scale), "scale must be positive, got " << scale);
  std::vector<Joint> joints = model.joints();
  for (Joint& j : joints) {
    j.offset_in_parent *= scale;
    if (j.capsule) {
      j.capsule->from_in_segment *= scale;
      j.capsule->to_in_segment *= scale;
      j.capsule->radius_m *= scale;
    }
  }
  std::vector<Marker> markers = model.markers();
  for (Marker& m : markers) m.offset_in_segment *= scale;
  return KinematicModel(model.Name(), std::move(joints), std::move(markers));
}

Motion ScaleMotion(const Motion& motion, double scale) {
  MOCAP_CHECK(scale > 0 && std::isfinite(scale), "scale must be positive, got " << scale);
  Motion out = motion;
  for (int f = 0; f < out.NumFrames(); ++f) out.RootPositionInWorld(f) *= scale;
  return out;
}

Motion HoldFrame(const Motion& motion, int frame, double duration_s) {
  MOCAP_CHECK(frame >= 0 && frame < motion.NumFrames(), "frame " << frame << " outside the motion");
  MOCAP_CHECK(duration_s > 0, "duration_s must be positive");
  const int n = static_cast<int>(std::lround(duration_s * motion.FrameRateHz())) + 1;
  return SampleMotion(motion, std::vector<double>(n, static_cast<double>(frame)));
}

void RangeOfMotionOptions::Check() const {
  MOCAP_CHECK(seconds_per_axis > 0.05, "seconds_per_axis must exceed 0.05 s");
  MOCAP_CHECK(fraction_of_limits > 0 && fraction_of_limits <= 1, "fraction_of_limits must be in (0, 1]");
  MOCAP_CHECK(default_limit_deg > 0 && default_limit_deg <= 180, "default_limit_deg must be in (0, 180]");
}

Motion RangeOfMotion(const KinematicModel& model, const Motion& base, const RangeOfMotionOptions& options) {
  options.Check();
  CheckMotionMatchesModel(model, base);
  std::vector<int> joints;
  if (options.joints.empty()) {
    for (int j = 1; j < model.NumJoints(); ++j) {
      if (model.joint(j).type != JointType::kFixed) joints.push_back(j);
    }
  } else {
    for (const std::string& name : options.joints) {
      const auto j = model.JointIndex(name);
      MOCAP_CHECK(j.has_value(),
                  "range of motion: unknown joint '" << name << "' (model '" << model.Name() << "')");
      MOCAP_CHECK(*j != 0,
                  "range of motion: '" << name << "' is the root, which has no joint limits to exercise");
      MOCAP_CHECK(model.joint(*j).type != JointType::kFixed,
                  "range of motion: joint '" << name << "' is fixed");
      joints.push_back(*j);
    }
  }
  // (joint, axis index, axis in joint frame, lower, upper, left-multiply) per excursion.
  struct Excursion {
    int joint;
    Eigen::Vector3d axis;
    double lower_rad, upper_rad;
    bool left;  // Universal first axis: R0 * (R0(b0) R1(b1)) keeps the universal form.
  };
  std::vector<Excursion> excursions;
  const double fallback = options.default_limit_deg * kRadPerDeg;
  for (int j : joints) {
    const Joint& joint = model.joint(j);
    auto limit = [&](int k) {
      return k < static_cast<int>(joint.limits_rad.size()) ? joint.limits_rad[k]
                                                           : std::make_pair(-fallback, fallback);
    };
    if (joint.type == JointType::kBall) {
      for (int k = 0; k < 3; ++k)
        excursions.push_back({j, Eigen::Vector3d::Unit(k), limit(k).first, limit(k).second, false});
    } else {
      for (int k = 0; k < static_cast<int>(joint.axes.size()); ++k) {
        excursions.push_back({j, joint.axes[k], limit(k).first, limit(k).second,
                              joint.type == JointType::kUniversal && k == 0});
      }
    }
  }
  MOCAP_CHECK(!excursions.empty(), "range of motion: no joint to exercise");
  const int per_axis =
      std::max(2, static_cast<int>(std::lround(options.seconds_per_axis * base.FrameRateHz())));
  Motion motion(base.JointNames(), static_cast<int>(excursions.size()) * per_axis + 1, base.FrameRateHz());
  int f = 0;
  for (const Excursion& e : excursions) {
    for (int i = 0; i < per_axis; ++i, ++f) {
      for (int j = 0; j < model.NumJoints(); ++j) motion.LocalRotation(f, j) = base.LocalRotation(0, j);
      motion.RootPositionInWorld(f) = base.RootPositionInWorld(0);
      const double s = std::sin(2 * std::numbers::pi * i / per_axis);
      const double angle = options.fraction_of_limits *
                           (s > 0 ? s * std::max(e.upper_rad, 0.0) : -s * std::min(e.lower_rad, 0.0));
      const Eigen::Quaterniond dq(Eigen::AngleAxisd(angle, e.axis));
      Eigen::Quaterniond& q = motion.LocalRotation(f, e.joint);
      q = (e.left ? dq * q : q * dq).normalized();
    }
  }
  for (int j = 0; j < model.NumJoints(); ++j) motion.LocalRotation(f, j) = base.LocalRotation(0, j);
  motion.RootPositionInWorld(f) = base.RootPositionInWorld(0);
  // Vertically only: the pelvis stays where the base pose has it while a leg swings. Planting the feet
  // would move the body by half the stance width within the frames in which one foot rises 3 cm (the
  // support point jumps from between the feet to the standing foot), 9 cm in a frame at 120 Hz.
  PlaceOnFloor(model, &motion, {}, /*plant_feet=*/false);
  return motion;
}

}  // namespace mocap::sim
