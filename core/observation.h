// core/observation.h — 2-D marker observations (blob centroids) of a take, as in obs.csv + take.json.
//
// Memory. A lab take (40 cameras, 120 Hz, 10 minutes, about 50 blobs per camera frame) holds about 14
// million observations, so an Observation2d is 32 bytes (checked below):
//   pixel_px     2 x double  16  pixels keep the exact value their shortest-form text reads back as
//   label        int32        4  an index into Take::labels (a std::string per blob would be 32 bytes alone)
//   camera       uint16       2  up to 65535 cameras
//   has_diameter bool         1  (+1 padding)
//   weight       float        4  a confidence in [0, 1]: 7 significant digits are plenty
//   diameter_px  float        4  a blob size in pixels, likewise
// The frame is not stored per blob: ObservationsByFrame keeps the blobs grouped by frame with one offset
// per frame (8 bytes per frame, ~0.05 byte per blob in a lab take), so the blobs of a frame are a span.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace mocap {

// One blob seen by one camera in one frame (the frame is where it sits in ObservationsByFrame).
struct Observation2d {
  static constexpr std::int32_t kUnlabelled = -1;
  Eigen::Vector2d pixel_px{0, 0};    // Raw (distorted) image coordinates, pixel centres on integers.
  std::int32_t label = kUnlabelled;  // Index into Take::labels, kUnlabelled for an unlabelled blob.
  std::uint16_t camera = 0;          // Index into Take::cameras (MapTakeOntoRig finds the rig's camera).
  bool has_diameter = false;         // Whether diameter_px is known.
  float weight = 1;                  // Confidence in [0, 1]; 1 when the file has none.
  float diameter_px = 0;             // Blob diameter, pixels, > 0; meaningful only when has_diameter.

  std::optional<double> DiameterPx() const {
    return has_diameter ? std::optional<double>(diameter_px) : std::nullopt;
  }
  void SetDiameterPx(double diameter) {
    has_diameter = true;
    diameter_px = static_cast<float>(diameter);
  }
};
static_assert(sizeof(Observation2d) == 32, "see the memory budget above");

// The observations of a take, grouped by frame: frame f's blobs are contiguous, in the order they were
// added. Iterating yields every observation, frame after frame.
class ObservationsByFrame {
 public:
  ObservationsByFrame() = default;
  // Groups observations by frame (frames[i] is the frame of observations[i], each >= 0), keeping the order
  // of the observations within a frame; linear time (a counting sort when the frames are not in order).
  ObservationsByFrame(std::span<const int> frames, std::vector<Observation2d> observations);

  // Appends an observation of `frame`, which must not be before the last frame added (std::invalid_argument).
  void Add(int frame, const Observation2d& observation);
  void Reserve(std::size_t num_observations) { observations_.reserve(num_observations); }

  std::size_t size() const { return observations_.size(); }
  bool empty() const { return observations_.empty(); }
  const Observation2d& operator[](std::size_t i) const { return observations_[i]; }
  Observation2d& operator[](std::size_t i) { return observations_[i]; }
  auto begin() const { return observations_.begin(); }
  auto end() const { return observations_.end(); }
  auto begin() { return observations_.begin(); }
  auto end() { return observations_.end(); }

  // The observations of one frame; empty for a frame without any (also past the last frame added). Frames
  // are checked to be >= 0 (std::invalid_argument).
  std::span<const Observation2d> Frame(int frame) const;
  std::span<Observation2d> Frame(int frame);
  // Index of the first observation of `frame` (= size() past the last frame added).
  std::size_t FrameBegin(int frame) const;
  // The frame of observation i (binary search over the frame offsets).
  int FrameOf(std::size_t i) const;
  // One past the last frame that has an observation (0 when empty).
  int NumIndexedFrames() const { return static_cast<int>(frame_begin_.size()) - 1; }
  // Bytes held (capacity of the observations and of the offsets), for memory budgets.
  std::size_t MemoryBytes() const;

 private:
  std::vector<Observation2d> observations_;
  std::vector<std::size_t> frame_begin_{0};  // Frame f: [frame_begin_[f], frame_begin_[f + 1]).
};

struct ImageSize {
  int width_px = 0;
  int height_px = 0;
  bool operator==(const ImageSize&) const = default;
};

// A recording: the frame rate, the frame count, the cameras by name (in the take's own order, which need not
// be the rig's), their image sizes when known, a table of labels, and every observation grouped by frame,
// sorted by camera within a frame as the readers return them.
struct Take {
  double frame_rate_hz = 0;
  int num_frames = 0;
  std::vector<std::string> cameras;
  std::vector<std::optional<ImageSize>> image_sizes;  // Empty (none known) or one per camera.
  std::vector<std::string> labels;                    // Observation2d::label indexes it.
  ObservationsByFrame observations;

  double TimeS(int frame) const { return frame / frame_rate_hz; }
  int NumObservations() const { return static_cast<int>(observations.size()); }
  // The label's index in `labels`, appended when new (linear in the labels: readers keep their own map).
  std::int32_t AddLabel(std::string_view label);
  // The label text, "" for an unlabelled blob.
  std::string_view LabelOf(const Observation2d& observation) const;
  // The image size of a camera, std::nullopt when the take does not know it.
  std::optional<ImageSize> ImageSizeOf(int camera) const;
  void SortObservations();  // Stable sort by camera within each frame.
  // Throws std::invalid_argument when a camera name is empty or repeated, image_sizes has the wrong length
  // or a size is not positive, observations lie past num_frames, an index (camera, label) is out of range,
  // or a number is not finite (weight < 0, diameter <= 0).
  void Check() const;
};

}  // namespace mocap
