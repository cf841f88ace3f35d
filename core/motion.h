// core/motion.h — a motion on a kinematic model: per frame the root position in the world and every joint's
// local rotation (child relative to parent, in the model's rest frame; the root's is its world orientation).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap {

class Motion {
 public:
  Motion() = default;
  // All frames at the rest pose: root at the origin, identity rotations.
  Motion(std::vector<std::string> joint_names, int num_frames, double frame_rate_hz);

  int NumFrames() const { return num_frames_; }
  int NumJoints() const { return static_cast<int>(joint_names_.size()); }
  double FrameRateHz() const { return frame_rate_hz_; }
  void SetFrameRateHz(double frame_rate_hz) { frame_rate_hz_ = frame_rate_hz; }
  double TimeS(int frame) const { return frame / frame_rate_hz_; }
  const std::vector<std::string>& JointNames() const { return joint_names_; }

  // Indices are checked (std::invalid_argument).
  const Eigen::Vector3d& RootPositionInWorld(int frame) const;
  Eigen::Vector3d& RootPositionInWorld(int frame);
  const Eigen::Quaterniond& LocalRotation(int frame, int joint) const;
  Eigen::Quaterniond& LocalRotation(int frame, int joint);
  // The local rotations of one frame, NumJoints() of them, contiguous.
  const Eigen::Quaterniond* FrameRotations(int frame) const { return &LocalRotation(frame, 0); }

  // Frames [first, first + count) as a new motion.
  Motion Slice(int first, int count) const;
  // Throws std::invalid_argument unless the rate is positive and every number finite with unit quaternions
  // (1e-6).
  void Check() const;

 private:
  std::vector<std::string> joint_names_;
  int num_frames_ = 0;
  double frame_rate_hz_ = 0;
  std::vector<Eigen::Vector3d> root_positions_in_world_;
  std::vector<Eigen::Quaterniond> local_rotations_;  // Frame-major.
};

}  // namespace mocap
