#include "core/observation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace mocap {

ObservationsByFrame::ObservationsByFrame(std::span<const int> frames,
                                         std::vector<Observation2d> observations) {
  MOCAP_CHECK(frames.size() == observations.size(),
              frames.size() << " frames for " << observations.size() << " observations");
  int max_frame = -1;
  bool ordered = true;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    MOCAP_CHECK(frames[i] >= 0, "negative frame " << frames[i]);
    ordered = ordered && frames[i] >= max_frame;
    max_frame = std::max(max_frame, frames[i]);
  }
  frame_begin_.assign(static_cast<std::size_t>(max_frame) + 2, 0);
  for (int f : frames) ++frame_begin_[f + 1];
  for (std::size_t f = 1; f < frame_begin_.size(); ++f) frame_begin_[f] += frame_begin_[f - 1];
  if (ordered) {
    observations_ = std::move(observations);
    return;
  }
  observations_.resize(observations.size());
  std::vector<std::size_t> next(frame_begin_.begin(), frame_begin_.end() - 1);
  for (std::size_t i = 0; i < frames.size(); ++i) observations_[next[frames[i]]++] = observations[i];
}

void ObservationsByFrame::Add(int frame, const Observation2d& observation) {
  MOCAP_CHECK(frame >= 0 && frame >= NumIndexedFrames() - 1,
              "observation of frame " << frame << " added after frame " << NumIndexedFrames() - 1);
  while (NumIndexedFrames() <= frame) frame_begin_.push_back(frame_begin_.back());
  observations_.push_back(observation);
  ++frame_begin_.back();
}

std::size_t ObservationsByFrame::FrameBegin(int frame) const {
  MOCAP_CHECK(frame >= 0, "negative frame " << frame);
  return frame < NumIndexedFrames() ? frame_begin_[frame] : observations_.size();
}

std::span<const Observation2d> ObservationsByFrame::Frame(int frame) const {
  const std::size_t begin = FrameBegin(frame);
  const std::size_t end = frame < NumIndexedFrames() ? frame_begin_[frame + 1] : begin;
  return std::span<const Observation2d>(observations_).subspan(begin, end - begin);
}

std::span<Observation2d> ObservationsByFrame::Frame(int frame) {
  const std::size_t begin = FrameBegin(frame);
  const std::size_t end = frame < NumIndexedFrames() ? frame_begin_[frame + 1] : begin;
  return std::span<Observation2d>(observations_).subspan(begin, end - begin);
}

int ObservationsByFrame::FrameOf(std::size_t i) const {
  MOCAP_CHECK(i < observations_.size(), "observation " << i << " of " << observations_.size());
  // The last frame whose begin is <= i (frames without observations share their begin with the next one).
  const auto it = std::upper_bound(frame_begin_.begin(), frame_begin_.end(), i);
  return static_cast<int>(it - frame_begin_.begin()) - 1;
}

std::size_t ObservationsByFrame::MemoryBytes() const {
  return observations_.capacity() * sizeof(Observation2d) + frame_begin_.capacity() * sizeof(std::size_t);
}

std::int32_t Take::AddLabel(std::string_view label) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) return static_cast<std::int32_t>(i);
  }
  labels.emplace_back(label);
  return static_cast<std::int32_t>(labels.size() - 1);
}

std::string_view Take::LabelOf(const Observation2d& observation) const {
  if (observation.label == Observation2d::kUnlabelled) return {};
  MOCAP_CHECK(observation.label >= 0 && observation.label < static_cast<std::int32_t>(labels.size()),
              "label index " << observation.label << " out of range");
  return labels[observation.label];
}

std::optional<ImageSize> Take::ImageSizeOf(int camera) const {
  MOCAP_CHECK(camera >= 0 && camera < static_cast<int>(cameras.size()),
              "camera " << camera << " out of range");
  return image_sizes.empty() ? std::nullopt : image_sizes[camera];
}

void Take::SortObservations() {
  for (int f = 0; f < observations.NumIndexedFrames(); ++f) {
    const std::span<Observation2d> frame = observations.Frame(f);
    auto by_camera = [](const Observation2d& a, const Observation2d& b) { return a.camera < b.camera; };
    if (!std::is_sorted(frame.begin(), frame.end(), by_camera))
      std::stable_sort(frame.begin(), frame.end(), by_camera);
  }
}

void Take::Check() const {
  MOCAP_CHECK(std::isfinite(frame_rate_hz) && frame_rate_hz > 0, "take: frame rate must be positive");
  MOCAP_CHECK(num_frames >= 0, "take: negative frame count");
  std::set<std::string_view> names;
  for (const std::string& name : cameras) {
    MOCAP_CHECK(!name.empty(), "take: a camera has an empty name");
    MOCAP_CHECK(names.insert(name).second, "take: camera '" << name << "' is listed twice");
  }
  MOCAP_CHECK(cameras.size() <= 65536, "take: " << cameras.size() << " cameras, at most 65536");
  MOCAP_CHECK(image_sizes.empty() || image_sizes.size() == cameras.size(),
              "take: " << image_sizes.size() << " image sizes for " << cameras.size() << " cameras");
  for (std::size_t c = 0; c < image_sizes.size(); ++c) {
    MOCAP_CHECK(!image_sizes[c] || (image_sizes[c]->width_px > 0 && image_sizes[c]->height_px > 0),
                "take: camera '" << cameras[c] << "' has a non-positive image size");
  }
  MOCAP_CHECK(observations.NumIndexedFrames() <= num_frames,
              "take: observation frame " << observations.NumIndexedFrames() - 1 << " out of range");
  for (const Observation2d& o : observations) {
    MOCAP_CHECK(o.camera < cameras.size(), "take: observation camera index " << o.camera << " out of range");
    MOCAP_CHECK(o.label == Observation2d::kUnlabelled ||
                    (o.label >= 0 && o.label < static_cast<std::int32_t>(labels.size())),
                "take: observation label index " << o.label << " out of range");
    MOCAP_CHECK(o.pixel_px.allFinite() && std::isfinite(o.weight) && o.weight >= 0,
                "take: non-finite observation or negative weight");
    MOCAP_CHECK(!o.has_diameter || (std::isfinite(o.diameter_px) && o.diameter_px > 0),
                "take: blob diameter must be positive");
  }
}

}  // namespace mocap
