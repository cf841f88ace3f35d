#include "core/motion.h"

#include <cmath>
#include <utility>

#include "core/error.h"

namespace mocap {

Motion::Motion(std::vector<std::string> joint_names, int num_frames, double frame_rate_hz)
    : joint_names_(std::move(joint_names)), num_frames_(num_frames), frame_rate_hz_(frame_rate_hz) {
  MOCAP_CHECK(num_frames >= 0, "negative frame count " << num_frames);
  root_positions_in_world_.assign(num_frames, Eigen::Vector3d::Zero());
  local_rotations_.assign(static_cast<size_t>(num_frames) * joint_names_.size(),
                          Eigen::Quaterniond::Identity());
}

const Eigen::Vector3d& Motion::RootPositionInWorld(int frame) const {
  MOCAP_CHECK(frame >= 0 && frame < num_frames_,
              "frame " << frame << " out of range [0, " << num_frames_ << ")");
  return root_positions_in_world_[frame];
}

Eigen::Vector3d& Motion::RootPositionInWorld(int frame) {
  return const_cast<Eigen::Vector3d&>(std::as_const(*this).RootPositionInWorld(frame));
}

const Eigen::Quaterniond& Motion::LocalRotation(int frame, int joint) const {
  MOCAP_CHECK(frame >= 0 && frame < num_frames_ && joint >= 0 && joint < NumJoints(),
              "(frame " << frame << ", joint " << joint << ") out of range");
  return local_rotations_[static_cast<size_t>(frame) * NumJoints() + joint];
}

Eigen::Quaterniond& Motion::LocalRotation(int frame, int joint) {
  return const_cast<Eigen::Quaterniond&>(std::as_const(*this).LocalRotation(frame, joint));
}

Motion Motion::Slice(int first, int count) const {
  MOCAP_CHECK(first >= 0 && count >= 0 && first + count <= num_frames_, "slice out of range");
  Motion out(joint_names_, count, frame_rate_hz_);
  for (int f = 0; f < count; ++f) {
    out.RootPositionInWorld(f) = RootPositionInWorld(first + f);
    for (int j = 0; j < NumJoints(); ++j) out.LocalRotation(f, j) = LocalRotation(first + f, j);
  }
  return out;
}

void Motion::Check() const {
  MOCAP_CHECK(std::isfinite(frame_rate_hz_) && frame_rate_hz_ > 0, "motion: frame rate must be positive");
  for (int f = 0; f < num_frames_; ++f) {
    MOCAP_CHECK(root_positions_in_world_[f].allFinite(), "motion: non-finite root position in frame " << f);
    for (int j = 0; j < NumJoints(); ++j) {
      const Eigen::Quaterniond& q = LocalRotation(f, j);
      MOCAP_CHECK(q.coeffs().allFinite() && std::abs(q.norm() - 1) < 1e-6,
                  "motion: joint '" << joint_names_[j] << "' has a non-unit rotation in frame " << f);
    }
  }
}

}  // namespace mocap
