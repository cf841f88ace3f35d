#include "sim/calibration_captures.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {}  // namespace

void WandOptions::Check() const {
  MOCAP_CHECK(marker_positions_m.size() >= 2, "a wand needs at least two markers");
  for (std::size_t i = 1; i < marker_positions_m.size(); ++i) {
    MOCAP_CHECK(marker_positions_m[i] > marker_positions_m[i - 1], "wand marker positions must increase");
  }
  MOCAP_CHECK(num_frames >= 1, "wand num_frames must be at least 1");
  MOCAP_CHECK(duration_s > 0 && std::isfinite(duration_s), "wand duration_s must be positive");
  MOCAP_CHECK((volume_max_m.array() > volume_min_m.array()).all(),
              "wand volume needs min < max on every axis");
  MOCAP_CHECK(marker_diameter_m > 0, "marker diameter must be positive");
}

void LFrameOptions::Check() const {
  MOCAP_CHECK(points_m.size() >= 3 && points_m.size() == names.size(), "an L-frame needs >= 3 named points");
  MOCAP_CHECK(num_frames >= 1, "L-frame num_frames must be at least 1");
  MOCAP_CHECK(marker_diameter_m > 0 && marker_height_m >= 0,
              "L-frame marker size and height must be positive");
}

double WandFrameRateHz(const WandOptions& options) {
  options.Check();
  return options.num_frames / options.duration_s;
}

PointTrack WandWave(const WandOptions& options, std::uint64_t seed) {
  options.Check();
  std::mt19937_64 rng = StreamRng(seed, "wand");
  const Eigen::Vector3d centre = 0.5 * (options.volume_min_m + options.volume_max_m);
  // The wand's half length keeps its markers inside the volume.
  const double length = options.marker_positions_m.back() - options.marker_positions_m.front();
  const Eigen::Vector3d half =
      (0.5 * (options.volume_max_m - options.volume_min_m).array() - 0.5 * length).max(0.05);
  const double k[3] = {0.05, 0.25, 1.0 / 15};  // Hz.
  double freq[3], phase[3];
  for (int i = 0; i < 3; ++i) {
    freq[i] = k[i] * (1 + 0.1 * Uniform(rng, -1, 1));
    phase[i] = Uniform(rng, 0, 2 * std::numbers::pi);
  }
  const double azimuth_phase = Uniform(rng, 0, 2 * std::numbers::pi),
               elevation_phase = Uniform(rng, 0, 2 * std::numbers::pi);
  PointTrack track;
  for (std::size_t i = 0; i < options.marker_positions_m.size(); ++i) {
    track.names.push_back("wand" + std::to_string(i + 1));
    track.diameters_m.push_back(options.marker_diameter_m);
  }
  const double mid = 0.5 * (options.marker_positions_m.front() + options.marker_positions_m.back());
  const double frame_rate_hz = WandFrameRateHz(options);
  for (int f = 0; f < options.num_frames; ++f) {
    const double t = f / frame_rate_hz;
    Eigen::Vector3d c;
    for (int i = 0; i < 3; ++i)
      c[i] = centre[i] + half[i] * std::sin(2 * std::numbers::pi * freq[i] * t + phase[i]);
    const double azimuth = 2 * std::numbers::pi * (1.0 / 3) * t + azimuth_phase;
    const double elevation = 0.7 * std::sin(2 * std::numbers::pi * 0.2 * t + elevation_phase);
    const Eigen::Vector3d d(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                            std::cos(elevation) * std::cos(azimuth));
    std::vector<Eigen::Vector3d> points;
    for (double p : options.marker_positions_m) points.push_back(c + (p - mid) * d);
    track.frames.push_back(std::move(points));
  }
  return track;
}

PointTrack LFrame(const LFrameOptions& options) {
  options.Check();
  PointTrack track;
  track.names = options.names;
  track.diameters_m.assign(options.points_m.size(), options.marker_diameter_m);
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : options.points_m)
    points.push_back(p + Eigen::Vector3d(0, options.marker_height_m, 0));
  track.frames.assign(options.num_frames, points);
  return track;
}

}  // namespace mocap::sim
