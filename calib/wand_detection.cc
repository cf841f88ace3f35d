#include "calib/wand_detection.h"

#include <cmath>

#include "core/error.h"

namespace mocap {

double WandGeometry::MiddleRatio() const {
  return (marker_positions_m[1] - marker_positions_m[0]) / (marker_positions_m[2] - marker_positions_m[0]);
}

void WandGeometry::Check() const {
  MOCAP_CHECK(marker_positions_m.size() == 3,
              "wand: expected 3 marker positions, got " << marker_positions_m.size());
  for (double p : marker_positions_m) MOCAP_CHECK(std::isfinite(p), "wand: marker positions must be finite");
  MOCAP_CHECK(marker_positions_m[0] < marker_positions_m[1] && marker_positions_m[1] < marker_positions_m[2],
              "wand: marker positions must increase strictly");
  MOCAP_CHECK(std::abs(MiddleRatio() - 0.5) > 0.05,
              "wand: the middle marker must not sit at the centre (its ends could not be told apart)");
}

void WandDetectionOptions::Check() const {
  MOCAP_CHECK(max_line_distance_px >= 0 && std::isfinite(max_line_distance_px),
              "max_line_distance_px must be >= 0");
  MOCAP_CHECK(max_line_distance_fraction >= 0 && max_line_distance_fraction < 0.5,
              "max_line_distance_fraction must be in [0, 0.5)");
  MOCAP_CHECK(max_ratio_error > 0 && max_ratio_error < 0.5, "max_ratio_error must be in (0, 0.5)");
  MOCAP_CHECK(min_length_px >= 0 && std::isfinite(min_length_px), "min_length_px must be >= 0");
  MOCAP_CHECK(max_blobs >= 3, "max_blobs must be >= 3");
}

WandInImage FindWandInImage(std::span<const Eigen::Vector2d> blobs, const WandGeometry& wand,
                            const WandDetectionOptions& options) {
  WandInImage out;
  const int n = static_cast<int>(blobs.size());
  if (n < 3) return out;
  if (n > options.max_blobs) {
    out.status = WandImageStatus::kAmbiguous;
    return out;
  }
  const double ratio = wand.MiddleRatio();
  int matches = 0;
  for (int e0 = 0; e0 < n; ++e0) {
    for (int e2 = 0; e2 < n; ++e2) {
      if (e2 == e0) continue;
      const Eigen::Vector2d axis = blobs[e2] - blobs[e0];
      const double length = axis.norm();
      if (length < std::max(options.min_length_px, 1e-9)) continue;
      const Eigen::Vector2d unit = axis / length;
      const double tolerance = options.max_line_distance_px + options.max_line_distance_fraction * length;
      for (int m = 0; m < n; ++m) {
        if (m == e0 || m == e2) continue;
        const Eigen::Vector2d d = blobs[m] - blobs[e0];
        const double along = d.dot(unit) / length;
        const double across = std::abs(d.x() * unit.y() - d.y() * unit.x());
        if (across > tolerance || std::abs(along - ratio) > options.max_ratio_error) continue;
        ++matches;
        out.blobs = {e0, m, e2};
      }
    }
  }
  out.status = matches == 1   ? WandImageStatus::kFound
               : matches == 0 ? WandImageStatus::kNotFound
                              : WandImageStatus::kAmbiguous;
  if (out.status != WandImageStatus::kFound) out.blobs = {-1, -1, -1};
  return out;
}

WandSightings DetectWand(const Take& take, const WandGeometry& wand, const WandDetectionOptions& options) {
  wand.Check();
  options.Check();
  const int num_cameras = static_cast<int>(take.cameras.size());
  WandSightings out;
  out.found.assign(num_cameras, 0);
  out.not_found.assign(num_cameras, 0);
  out.ambiguous.assign(num_cameras, 0);
  std::vector<Eigen::Vector2d> blobs;
  for (int frame = 0; frame < take.observations.NumIndexedFrames(); ++frame) {
    const std::span<const Observation2d> obs = take.observations.Frame(frame);
    // Within a frame the blobs are sorted by camera: one image after the other.
    for (std::size_t begin = 0; begin < obs.size();) {
      std::size_t end = begin;
      while (end < obs.size() && obs[end].camera == obs[begin].camera) ++end;
      blobs.clear();
      for (std::size_t i = begin; i < end; ++i) blobs.push_back(obs[i].pixel_px);
      const int camera = obs[begin].camera;
      const WandInImage found = FindWandInImage(blobs, wand, options);
      switch (found.status) {
        case WandImageStatus::kFound:
          ++out.found[camera];
          out.sightings.push_back(
              {frame, camera, {blobs[found.blobs[0]], blobs[found.blobs[1]], blobs[found.blobs[2]]}});
          break;
        case WandImageStatus::kNotFound:
          ++out.not_found[camera];
          break;
        case WandImageStatus::kAmbiguous:
          ++out.ambiguous[camera];
          break;
      }
      begin = end;
    }
  }
  return out;
}

}  // namespace mocap
