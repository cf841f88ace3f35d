// sim/motion_modifiers.h — transformations of a motion whose result is known exactly (ground truth for time
// alignment and for the rotation/translation invariance of motion comparison), and the calibration takes
// built from any model: a static trial and a range-of-motion take.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/motion.h"

namespace mocap::sim {

// A smooth monotone time warp. Take B has N_b = round((N_a - 1) * duration_ratio) + 1 frames, and frame b of
// B shows take A at the real-valued frame
//   a(b) = (N_a - 1) * g(b / (N_b - 1)),   g(u) = u + wiggle * sin(2 pi k u) / (2 pi k),   k = cycles,
// so g(0) = 0, g(1) = 1 and g'(u) = 1 + wiggle cos(2 pi k u) >= 1 - wiggle > 0: strictly increasing for
// wiggle < 1. B's playback speed relative to A varies between (1 - wiggle) and (1 + wiggle) times 1 / ratio.
struct TimeWarpOptions {
  double duration_ratio = 1.25;  // Duration of B over duration of A (> 0).
  double wiggle = 0.3;           // In [0, 1).
  int cycles = 2;                // >= 1.
  void Check() const;
};

struct WarpedMotion {
  Motion motion;                // Take B.
  std::vector<double> a_frame;  // a(b) per frame b of B (warp.csv: b_frame,a_frame).
};

WarpedMotion TimeWarp(const Motion& a, const TimeWarpOptions& options);
// Take A sampled at real-valued frames (clamped to [0, N_a - 1]): root positions interpolated linearly,
// rotations by slerp between the two neighbouring frames.
Motion SampleMotion(const Motion& a, const std::vector<double>& a_frames);

// Rotates the whole motion about the vertical (y) axis through the world origin by yaw_deg, then translates
// it: root_position' = R_y * root_position + translation_m, root_rotation' = R_y * root_rotation.
Motion RotateTranslate(const Motion& motion, double yaw_deg, const Eigen::Vector3d& translation_m);

// Uniform scale of a subject: every joint offset, capsule (end points and radius) and marker offset times
// `scale` (marker diameters unchanged). The motion's root positions scale with it (ScaleMotion); rotations
// do not.
KinematicModel ScaleModel(const KinematicModel& model, double scale);
Motion ScaleMotion(const Motion& motion, double scale);

// A static trial: frame `frame` of `motion` held for duration_s.
Motion HoldFrame(const Motion& motion, int frame, double duration_s);

// A range-of-motion take for subject calibration: from the pose of base frame 0, each listed joint (all
// non-root, non-fixed joints when the list is empty) is exercised about each of its axes in turn (ball: the
// x, y and z rotation-vector components; hinge and universal: their axes), one smooth excursion per axis
// lasting seconds_per_axis: 0 -> fraction * upper limit -> fraction * lower limit -> 0. Joints without
// limits use +-default_limit_deg. The result is put on the floor (PlaceOnFloor, vertically: the pelvis stays
// in place, as a subject standing on one leg holds it). An unknown joint name, or
// the root, throws std::invalid_argument naming it.
struct RangeOfMotionOptions {
  std::vector<std::string> joints;
  double seconds_per_axis = 0.8;
  double fraction_of_limits = 0.7;
  double default_limit_deg = 30;
  void Check() const;
};
Motion RangeOfMotion(const KinematicModel& model, const Motion& base, const RangeOfMotionOptions& options);

}  // namespace mocap::sim
