// tests/similarity/synthetic_motion.h — a small articulated body and smooth random motions on it, built in
// code, for the similarity tests (no files needed).
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/kinematic_model.h"
#include "core/motion.h"
#include "core/rigid3.h"

namespace mocap::testing {

// Root (free), spine, head, two arms (shoulder, elbow) and two legs (hip, knee), plus a fixed hand end: 10
// joints.
inline KinematicModel SmallBody() {
  auto joint = [](std::string name, int parent, JointType type, Eigen::Vector3d offset) {
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.type = type;
    j.offset_in_parent = offset;
    return j;
  };
  std::vector<Joint> joints = {
      joint("hips", -1, JointType::kFree, {0, 0, 0}),
      joint("spine", 0, JointType::kBall, {0, 0.25, 0}),
      joint("head", 1, JointType::kBall, {0, 0.35, 0.02}),
      joint("l_shoulder", 1, JointType::kBall, {0.2, 0.3, 0}),
      joint("l_elbow", 3, JointType::kBall, {0.3, 0, 0}),
      joint("r_shoulder", 1, JointType::kBall, {-0.2, 0.3, 0}),
      joint("r_elbow", 5, JointType::kBall, {-0.3, 0, 0}),
      joint("l_hip", 0, JointType::kBall, {0.1, -0.05, 0}),
      joint("l_knee", 7, JointType::kBall, {0, -0.45, 0}),
      joint("r_hand_end", 6, JointType::kFixed, {-0.25, 0, 0}),
  };
  return KinematicModel("small_body", joints);
}

inline Eigen::Quaterniond RotationY(double angle_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
}

// A smooth motion: every joint rotates about a random axis by a sum of two sinusoids, the root walks a curve
// and turns about y. Same seed, same motion.
inline Motion SmoothRandomMotion(const KinematicModel& model, int num_frames, unsigned seed,
                                 double frame_rate_hz = 60) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Motion motion(model.JointNames(), num_frames, frame_rate_hz);
  struct Wave {
    Eigen::Vector3d axis;
    double a1, w1, p1, a2, w2, p2;
  };
  std::vector<Wave> waves;
  for (int j = 0; j < model.NumJoints(); ++j) {
    waves.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(), 0.6 * u(rng),
                     0.05 + 0.1 * std::abs(u(rng)), 3 * u(rng), 0.3 * u(rng), 0.13 + 0.1 * std::abs(u(rng)),
                     3 * u(rng)});
  }
  const double heading0 = 3 * u(rng), turn = 0.01 * u(rng);
  for (int f = 0; f < num_frames; ++f) {
    for (int j = 0; j < model.NumJoints(); ++j) {
      const Wave& w = waves[j];
      const double angle = w.a1 * std::sin(w.w1 * f + w.p1) + w.a2 * std::sin(w.w2 * f + w.p2);
      motion.LocalRotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.axis));
    }
    const double heading = heading0 + turn * f;
    motion.LocalRotation(f, 0) = RotationY(heading) * motion.LocalRotation(f, 0);
    motion.RootPositionInWorld(f) = Eigen::Vector3d(
        0.02 * f * std::cos(heading), 0.9 + 0.05 * std::sin(0.2 * f), 0.02 * f * std::sin(heading));
  }
  return motion;
}

// The motion moved rigidly in the world: every frame's root pose premultiplied by world_from_world.
inline Motion TransformMotion(const Motion& motion, const Rigid3d& new_from_old) {
  Motion out = motion;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    out.RootPositionInWorld(f) = new_from_old * motion.RootPositionInWorld(f);
    out.LocalRotation(f, 0) = new_from_old.rotation * motion.LocalRotation(f, 0);
  }
  return out;
}

}  // namespace mocap::testing
