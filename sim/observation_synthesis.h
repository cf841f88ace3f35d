// sim/observation_synthesis.h — what each camera of a rig records of a scene of 3-D points (markers) per
// frame: unlabelled 2-D blobs as in obs.csv, with the truth of which point made each blob and why the others
// are missing.
//
// Per camera and frame, in this order:
//  1. Projection with the camera's distortion (core/camera.h). A point less than near_m in front of the
//     camera is dropped as kBehind; one whose pixel is outside the image, or whose undistorted direction lies
//     outside the camera's InvertibleRegion() (core/camera.h: the field of view widened by 20%, cut where the
//     distortion polynomial folds back into the image), as kOutside.
//  2. Self-occlusion (occlusion = true): the segment from the camera centre to the point passes within an
//     occluder capsule's radius -> kOccluded, with the occluding segment. A capsule that contains the point
//     does not occlude it (markers sit on the skin of their own segment's capsule; a marker pushed inside
//     stays visible).
//  3. Merging (merging = true): a blob's image diameter is max(min_blob_diameter_px, fx * diameter / depth);
//     two blobs closer than the mean of their diameters merge (transitively) into one blob at the centroid
//     of their true pixels weighted by blob area (diameter squared). The truth lists every point of a merged
//     blob.
//  4. Drop-out: each remaining blob is lost with probability dropout_rate (kDropped for each of its points).
//  5. Centroid noise: independent N(0, noise_px^2) on x and y of every blob (none when noise_px = 0: the
//     blob is then exactly the projection).
//  6. Ghosts: Poisson(ghost_rate) random false blobs per camera and frame, uniform over the image; and
//     reflections: Poisson(reflection_rate) new reflections per camera and frame, each at a uniform random
//     pixel, persisting for a uniform integer number of frames in [reflection_min_frames,
//     reflection_max_frames], with the centroid noise. Each ghost and reflection has a diameter uniform in
//     [ghost_diameter_min_px, ghost_diameter_max_px].
//  Every blob's observation carries its diameter (diameter_px in obs.csv), as blob detection measures it,
//  without noise; the take carries every camera's image size.
//  7. The blobs of each camera and frame are shuffled, so the order in obs.csv says nothing about identity.
// Randomness: streams per take (see sim/random.h): "<stream>/dropout", "<stream>/noise", "<stream>/ghosts",
// "<stream>/shuffle" and "<stream>/diameters" (ghosts), and "<stream>/reflection/<id>" per reflection (its
// diameter, the stream the image renderer draws it from), where <stream> names the take (e.g.
// "take/walk_fast").
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_rig.h"
#include "core/observation.h"

namespace mocap::sim {

struct ObservationOptions {
  double noise_px = 0.0;      // Standard deviation of the centroid noise per axis, pixels.
  double dropout_rate = 0.0;  // In [0, 1].
  bool occlusion = true;
  bool merging = true;
  double min_blob_diameter_px = 2.0;
  double ghost_rate = 0.0;       // Expected random ghosts per camera and frame.
  double reflection_rate = 0.0;  // Expected new reflections per camera and frame.
  int reflection_min_frames = 10, reflection_max_frames = 60;
  double near_m = 0.05;
  // Ghost and reflection blobs get a diameter uniform in [min, max] (the image renderer's defaults).
  double ghost_diameter_min_px = 3, ghost_diameter_max_px = 8;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

// An occluding body part in world coordinates.
struct WorldCapsule {
  Eigen::Vector3d from{0, 0, 0}, to{0, 0, 0};
  double radius_m = 0;
  int segment = -1;  // For the truth (joint index of the model), -1 when not a body segment.
};

enum class BlobKind { kMarker, kMerged, kGhost, kReflection };
enum class HiddenReason { kBehind, kOutside, kOccluded, kDropped };
const char* BlobKindName(BlobKind kind);            // "marker", "merged", "ghost", "reflection".
const char* HiddenReasonName(HiddenReason reason);  // "behind", "outside", "occluded", "dropped".

struct BlobTruth {
  BlobKind kind = BlobKind::kMarker;
  std::vector<int> points;  // Point indices that made the blob (empty for ghosts and reflections).
  Eigen::Vector2d true_pixel_px{0, 0};  // Before centroid noise.
  double diameter_px = 0;  // Image diameter (merged: sqrt of the sum of squares); ghosts: drawn (step 6).
  int reflection_id = -1;  // Per take, for kReflection.
};

struct HiddenTruth {
  int frame = 0, camera = 0, point = 0;
  HiddenReason reason = HiddenReason::kBehind;
  int occluder_segment = -1;  // For kOccluded.
};

struct ObservationCounts {
  std::int64_t point_views = 0;  // Points x cameras x frames.
  std::int64_t behind = 0, outside = 0, occluded = 0;
  std::int64_t single_blobs = 0;   // Blobs made by one point (before drop-out).
  std::int64_t merged_blobs = 0;   // Blobs made by two or more points (before drop-out).
  std::int64_t merged_points = 0;  // Points in merged blobs.
  std::int64_t dropped_blobs = 0, dropped_points = 0;
  std::int64_t ghosts = 0, reflections_started = 0, reflection_blobs = 0;
  std::int64_t camera_frames = 0;
};

struct SynthesizedTake {
  Take take;                     // Unlabelled blobs, sorted by (frame, camera).
  std::vector<BlobTruth> blobs;  // blobs[i] is the truth of take.observations[i].
  std::vector<HiddenTruth>
      hidden;  // Every (frame, camera, point) without its own blob, merged points excepted.
  ObservationCounts counts;
  std::vector<std::int64_t> marker_blobs_per_camera;  // Blobs made by points, per camera (after drop-out).
};

// Accumulates a take frame by frame. The rig must outlive the synthesizer (it is referenced, not copied).
class ObservationSynthesizer {
 public:
  ObservationSynthesizer(const CameraRig& rig, const ObservationOptions& options, double frame_rate_hz,
                         std::uint64_t seed, const std::string& stream);
  // Frame numbers must increase by one from 0. diameters_m: one per point.
  void AddFrame(const std::vector<Eigen::Vector3d>& points_in_world, const std::vector<double>& diameters_m,
                const std::vector<WorldCapsule>& occluders);
  SynthesizedTake Finish();

 private:
  struct Reflection {
    Eigen::Vector2d pixel_px;
    int frames_left;
    int id;
    double diameter_px;
  };
  const CameraRig& rig_;
  ObservationOptions options_;
  std::mt19937_64 dropout_rng_, noise_rng_, ghost_rng_, shuffle_rng_, diameter_rng_;
  std::uint64_t seed_;
  std::string stream_;
  std::vector<std::vector<Reflection>> reflections_;  // Per camera.
  std::vector<NormalizedRegion> invertible_;          // Per camera: where its distortion is one-to-one.
  int next_reflection_id_ = 0;
  int frame_ = 0;
  SynthesizedTake out_;
};

// Whether the segment [from, to] passes within `radius` of the segment [a, b] (closest distance < radius).
bool SegmentsCloserThan(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double radius);

}  // namespace mocap::sim
