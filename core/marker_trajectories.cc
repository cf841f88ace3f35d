#include "core/marker_trajectories.h"

#include <bit>
#include <utility>

#include "core/error.h"

namespace mocap {

CameraSet::CameraSet(std::initializer_list<int> cameras) {
  for (int c : cameras) Insert(c);
}

CameraSet CameraSet::FromMask(std::uint64_t mask) {
  CameraSet set;
  set.low_ = mask;
  return set;
}

void CameraSet::Insert(int camera) {
  MOCAP_CHECK(camera >= 0, "negative camera index " << camera);
  if (camera < 64) {
    low_ |= std::uint64_t{1} << camera;
    return;
  }
  const std::size_t word = static_cast<std::size_t>(camera) / 64 - 1;
  if (high_.size() <= word) high_.resize(word + 1, 0);
  high_[word] |= std::uint64_t{1} << (camera % 64);
}

bool CameraSet::Contains(int camera) const {
  if (camera < 0) return false;
  if (camera < 64) return (low_ >> camera) & 1;
  const std::size_t word = static_cast<std::size_t>(camera) / 64 - 1;
  return word < high_.size() && ((high_[word] >> (camera % 64)) & 1);
}

int CameraSet::Size() const {
  int n = std::popcount(low_);
  for (std::uint64_t w : high_) n += std::popcount(w);
  return n;
}

std::vector<int> CameraSet::Indices() const {
  std::vector<int> out;
  auto add = [&out](std::uint64_t bits, int base) {
    for (; bits; bits &= bits - 1) out.push_back(base + std::countr_zero(bits));
  };
  add(low_, 0);
  for (std::size_t w = 0; w < high_.size(); ++w) add(high_[w], 64 * static_cast<int>(w + 1));
  return out;
}

std::uint64_t CameraSet::Mask(int num_bits) const {
  MOCAP_CHECK(num_bits >= 0 && num_bits <= 64, "mask of " << num_bits << " bits");
  return num_bits == 64 ? low_ : low_ & ((std::uint64_t{1} << num_bits) - 1);
}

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
