#include "similarity/pose_features.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/forward_kinematics.h"

namespace mocap {

PoseFeatures ComputePoseFeatures(const KinematicModel& model, const Motion& motion) {
  CheckMotionMatchesModel(model, motion);
  MOCAP_CHECK(motion.NumFrames() > 0, "empty motion: no frames to compare");
  const int frames = motion.NumFrames(), joints = motion.NumJoints();
  PoseFeatures f;
  f.joint_names = motion.JointNames();
  f.frame_rate_hz = motion.FrameRateHz();
  f.x_m.resize(frames, joints);
  f.y_m.resize(frames, joints);
  f.z_m.resize(frames, joints);
  f.rotations_wxyz.resize(frames, 4 * joints);
  for (int j = 0; j < joints; ++j) f.rotates.push_back(model.joint(j).type != JointType::kFixed);
  std::vector<Rigid3d> poses(joints);
  for (int i = 0; i < frames; ++i) {
    MOCAP_CHECK(motion.RootPositionInWorld(i).allFinite(), "motion: non-finite root position in frame " << i);
    for (int j = 0; j < joints; ++j) {
      const Eigen::Quaterniond& q = motion.LocalRotation(i, j);
      MOCAP_CHECK(
          q.coeffs().allFinite() && std::abs(q.norm() - 1) < 1e-6,
          "motion: joint '" << f.joint_names[j] << "' has a non-finite or non-unit rotation in frame " << i);
      const double sign = q.w() < 0 ? -1 : 1;
      f.rotations_wxyz(i, 4 * j + 0) = sign * q.w();
      f.rotations_wxyz(i, 4 * j + 1) = sign * q.x();
      f.rotations_wxyz(i, 4 * j + 2) = sign * q.y();
      f.rotations_wxyz(i, 4 * j + 3) = sign * q.z();
    }
    SegmentPosesInWorld<double>(model, motion.RootPositionInWorld(i), motion.FrameRotations(i), poses.data());
    for (int j = 0; j < joints; ++j) {
      f.x_m(i, j) = poses[j].translation.x();
      f.y_m(i, j) = poses[j].translation.y();
      f.z_m(i, j) = poses[j].translation.z();
    }
  }
  return f;
}

PoseFeatures MarkerPoseFeatures(const MarkerTrajectories& markers, MarkerFeatureReport* report) {
  MOCAP_CHECK(markers.NumFrames() > 0, "empty marker take: no frames to compare");
  const int frames = markers.NumFrames();
  MarkerFeatureReport local;
  std::vector<int> kept;
  for (int m = 0; m < markers.NumMarkers(); ++m) {
    bool any = false;
    for (int i = 0; i < frames && !any; ++i) any = markers.At(i, m).has_value();
    if (any) {
      kept.push_back(m);
    } else {
      local.left_out.push_back(markers.MarkerNames()[m]);
    }
  }
  MOCAP_CHECK(!kept.empty(), "no marker of the take has a sample");
  PoseFeatures f;
  f.frame_rate_hz = markers.FrameRateHz();
  const int n = static_cast<int>(kept.size());
  f.x_m.resize(frames, n);
  f.y_m.resize(frames, n);
  f.z_m.resize(frames, n);
  f.rotations_wxyz = Eigen::MatrixXd::Zero(frames, 4 * n);
  for (int k = 0; k < n; ++k) {
    const int m = kept[k];
    f.joint_names.push_back(markers.MarkerNames()[m]);
    f.rotates.push_back(false);
    f.rotations_wxyz.col(4 * k).setOnes();
    int previous = -1;  // The last measured frame before i.
    for (int i = 0; i < frames; ++i) {
      if (!markers.At(i, m)) continue;
      const Eigen::Vector3d p = markers.At(i, m)->position_in_world;
      MOCAP_CHECK(p.allFinite(),
                  "marker '" << f.joint_names[k] << "' has a non-finite position in frame " << i);
      // Frames previous+1 .. i-1 between two samples (or before the first one: held).
      const Eigen::Vector3d from = previous < 0 ? p : markers.At(previous, m)->position_in_world;
      for (int g = previous + 1; g <= i; ++g) {
        const double t = previous < 0 ? 1.0 : static_cast<double>(g - previous) / (i - previous);
        const Eigen::Vector3d q = from + t * (p - from);
        f.x_m(g, k) = q.x();
        f.y_m(g, k) = q.y();
        f.z_m(g, k) = q.z();
      }
      local.filled_samples += i - previous - 1;
      previous = i;
    }
    const Eigen::Vector3d last = markers.At(previous, m)->position_in_world;  // Held to the end.
    for (int g = previous + 1; g < frames; ++g) {
      f.x_m(g, k) = last.x();
      f.y_m(g, k) = last.y();
      f.z_m(g, k) = last.z();
    }
    local.filled_samples += frames - 1 - previous;
  }
  if (report) *report = std::move(local);
  return f;
}

PoseFeatures SliceFrames(const PoseFeatures& features, int first, int count) {
  MOCAP_CHECK(
      first >= 0 && count > 0 && first + count <= features.NumFrames(),
      "frames [" << first << ", " << first + count << ") out of range [0, " << features.NumFrames() << ")");
  PoseFeatures out = features;
  out.x_m = features.x_m.middleRows(first, count);
  out.y_m = features.y_m.middleRows(first, count);
  out.z_m = features.z_m.middleRows(first, count);
  out.rotations_wxyz = features.rotations_wxyz.middleRows(first, count);
  return out;
}

PoseFeatures SubsampleFrames(const PoseFeatures& features, int factor) {
  MOCAP_CHECK(factor >= 1, "subsampling factor must be positive, got " << factor);
  const int frames = (features.NumFrames() + factor - 1) / factor;
  PoseFeatures out;
  out.joint_names = features.joint_names;
  out.rotates = features.rotates;
  out.frame_rate_hz = features.frame_rate_hz / factor;
  out.x_m.resize(frames, features.NumJoints());
  out.y_m.resize(frames, features.NumJoints());
  out.z_m.resize(frames, features.NumJoints());
  out.rotations_wxyz.resize(frames, features.rotations_wxyz.cols());
  for (int i = 0; i < frames; ++i) {
    out.x_m.row(i) = features.x_m.row(i * factor);
    out.y_m.row(i) = features.y_m.row(i * factor);
    out.z_m.row(i) = features.z_m.row(i * factor);
    out.rotations_wxyz.row(i) = features.rotations_wxyz.row(i * factor);
  }
  return out;
}

PoseFeatures SelectJoints(const PoseFeatures& features, const std::vector<int>& joints) {
  PoseFeatures out;
  out.frame_rate_hz = features.frame_rate_hz;
  const int frames = features.NumFrames(), n = static_cast<int>(joints.size());
  out.x_m.resize(frames, n);
  out.y_m.resize(frames, n);
  out.z_m.resize(frames, n);
  out.rotations_wxyz.resize(frames, 4 * n);
  for (int k = 0; k < n; ++k) {
    const int j = joints[k];
    MOCAP_CHECK(j >= 0 && j < features.NumJoints(), "joint index " << j << " out of range");
    out.joint_names.push_back(features.joint_names[j]);
    out.rotates.push_back(features.rotates.empty() || features.rotates[j]);
    out.x_m.col(k) = features.x_m.col(j);
    out.y_m.col(k) = features.y_m.col(j);
    out.z_m.col(k) = features.z_m.col(j);
    out.rotations_wxyz.middleCols(4 * k, 4) = features.rotations_wxyz.middleCols(4 * j, 4);
  }
  return out;
}

std::vector<std::string> JointListMismatch(const std::vector<std::string>& a,
                                           const std::vector<std::string>& b) {
  std::vector<std::string> out;
  const std::set<std::string> set_a(a.begin(), a.end()), set_b(b.begin(), b.end());
  for (const std::string& name : a) {
    if (!set_b.count(name)) out.push_back("only in A: '" + name + "'");
  }
  for (const std::string& name : b) {
    if (!set_a.count(name)) out.push_back("only in B: '" + name + "'");
  }
  if (out.empty()) {
    for (std::size_t j = 0; j < std::min(a.size(), b.size()); ++j) {
      if (a[j] != b[j]) out.push_back("joint " + std::to_string(j) + ": '" + a[j] + "' vs '" + b[j] + "'");
    }
  }
  if (out.empty() && a.size() != b.size()) {
    out.push_back("A has " + std::to_string(a.size()) + " joints, B has " + std::to_string(b.size()));
  }
  return out;
}

void CheckSameJoints(const PoseFeatures& a, const PoseFeatures& b) {
  const std::vector<std::string> mismatch = JointListMismatch(a.joint_names, b.joint_names);
  if (mismatch.empty()) return;
  std::ostringstream message;
  message << "the two motions have different skeletons (" << mismatch.size() << " differences";
  for (std::size_t k = 0; k < std::min<std::size_t>(mismatch.size(), 10); ++k) message << "; " << mismatch[k];
  if (mismatch.size() > 10) message << "; ...";
  message << ")";
  throw std::invalid_argument(message.str());
}

}  // namespace mocap
