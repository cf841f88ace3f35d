// core/marker_trajectories.h — labelled 3-D marker trajectories: per frame, per marker, explicitly missing or
// a sample with an optional residual and the set of cameras that contributed.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap {

// A set of camera indices, for any number of cameras: which cameras contributed to a sample. Cameras 0-63
// are held inline (no allocation for most rigs), more in a vector.
class CameraSet {
 public:
  CameraSet() = default;
  CameraSet(std::initializer_list<int> cameras);
  // Bit i of mask: camera i.
  static CameraSet FromMask(std::uint64_t mask);

  void Insert(int camera);  // camera >= 0 (std::invalid_argument otherwise).
  bool Contains(int camera) const;
  bool Empty() const { return low_ == 0 && high_.empty(); }
  int Size() const;
  std::vector<int> Indices() const;  // Ascending.
  // Cameras 0 .. num_bits - 1 as a mask (num_bits in [0, 64]): what a format with a num_bits-bit mask stores.
  std::uint64_t Mask(int num_bits) const;
  bool operator==(const CameraSet& other) const = default;

 private:
  std::uint64_t low_ = 0;            // Cameras 0-63.
  std::vector<std::uint64_t> high_;  // Word w: cameras 64 (w + 1) ...; no trailing zero words.
};

struct MarkerSample {
  Eigen::Vector3d position_in_world{0, 0, 0};  // Metres.
  std::optional<double> residual_m;            // Reconstruction residual, when known.
  // The cameras that contributed (indices into the rig's cameras), when known. C3D stores cameras 0-6 only
  // (core/io/c3d.h); markers.csv stores all (core/io/markers_csv.h).
  std::optional<CameraSet> cameras;
  // Not measured but computed from other samples (gap filling, reconstruct/gap_filling.h): its residual is
  // unknown and no camera contributed. C3D stores it as a residual of 0 (core/io/c3d.h), markers.csv in the
  // `filled` column (core/io/markers_csv.h).
  bool filled = false;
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
