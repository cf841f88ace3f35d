// core/marker_trajectories.h — labelled 3-D marker trajectories: per frame, per marker, explicitly missing or
// a sample with an optional residual and camera mask (as C3D stores them).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap {

struct MarkerSample {
  Eigen::Vector3d position_in_world{0, 0, 0};  // Metres.
  std::optional<double> residual_m;            // Reconstruction residual, when known.
  std::optional<std::uint16_t>
      camera_mask;  // Bit i: camera i contributed (C3D's 7 bits, or more), when known.
};

class MarkerTrajectories {
 public:
  MarkerTrajectories() = default;
  MarkerTrajectories(std::vector<std::string> marker_names, int num_frames, double frame_rate_hz);

  int NumFrames() const { return num_frames_; }
  int NumMarkers() const { return static_cast<int>(marker_names_.size()); }
  double FrameRateHz() const { return frame_rate_hz_; }
  void SetFrameRateHz(double frame_rate_hz) { frame_rate_hz_ = frame_rate_hz; }
  const std::vector<std::string>& MarkerNames() const { return marker_names_; }
  std::optional<int> IndexOf(const std::string& marker_name) const;

  // std::nullopt when the marker is missing in that frame. Indices are checked (std::invalid_argument).
  const std::optional<MarkerSample>& At(int frame, int marker) const;
  std::optional<MarkerSample>& At(int frame, int marker);
  void Set(int frame, int marker, const MarkerSample& sample) { At(frame, marker) = sample; }
  void SetMissing(int frame, int marker) { At(frame, marker).reset(); }

  int NumMissing() const;         // Missing (frame, marker) samples in all.
  int NumFramesWithGaps() const;  // Frames in which at least one marker is missing.

 private:
  std::vector<std::string> marker_names_;
  int num_frames_ = 0;
  double frame_rate_hz_ = 0;
  std::vector<std::optional<MarkerSample>> samples_;  // Frame-major: samples_[frame * NumMarkers() + marker].
};

}  // namespace mocap
