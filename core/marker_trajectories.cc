#include "core/marker_trajectories.h"

#include <utility>

#include "core/error.h"

namespace mocap {

MarkerTrajectories::MarkerTrajectories(std::vector<std::string> marker_names, int num_frames,
                                       double frame_rate_hz)
    : marker_names_(std::move(marker_names)), num_frames_(num_frames), frame_rate_hz_(frame_rate_hz) {
  MOCAP_CHECK(num_frames >= 0, "negative frame count " << num_frames);
  samples_.resize(static_cast<size_t>(num_frames) * marker_names_.size());
}

std::optional<int> MarkerTrajectories::IndexOf(const std::string& marker_name) const {
  for (int i = 0; i < NumMarkers(); ++i) {
    if (marker_names_[i] == marker_name) return i;
  }
  return std::nullopt;
}

const std::optional<MarkerSample>& MarkerTrajectories::At(int frame, int marker) const {
  MOCAP_CHECK(frame >= 0 && frame < num_frames_ && marker >= 0 && marker < NumMarkers(),
              "sample (frame " << frame << ", marker " << marker << ") out of range");
  return samples_[static_cast<size_t>(frame) * NumMarkers() + marker];
}

std::optional<MarkerSample>& MarkerTrajectories::At(int frame, int marker) {
  return const_cast<std::optional<MarkerSample>&>(std::as_const(*this).At(frame, marker));
}

int MarkerTrajectories::NumMissing() const {
  int missing = 0;
  for (const auto& s : samples_) missing += !s.has_value();
  return missing;
}

int MarkerTrajectories::NumFramesWithGaps() const {
  int frames = 0;
  for (int f = 0; f < num_frames_; ++f) {
    for (int m = 0; m < NumMarkers(); ++m) {
      if (!At(f, m)) {
        ++frames;
        break;
      }
    }
  }
  return frames;
}

}  // namespace mocap
