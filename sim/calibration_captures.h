// sim/calibration_captures.h — the calibration objects of a capture session, as moving 3-D points that go
// through the same observation synthesis as the subject's markers.
//
// Wand wave: a rigid wand with collinear markers at distances `marker_positions_m` from its first marker,
// its midpoint following a Lissajous path through the capture volume,
//   centre(t) = volume centre + half extent .* sin(2 pi k_i t / T + phi_i),
//   k = (2, 3, 5) / 2 * (1 + 0.1 u_i),
// (T the take's duration, u_i and phi_i random) so that a take of a few seconds sweeps the whole volume, and
// its direction turning smoothly: azimuth 2 pi (1.5 t / T) + phi, elevation 0.7 sin(2 pi 2 t / T + phi').
// L-frame: markers at fixed points of the floor frame (default (0,0,0), (0.2,0,0), (0.6,0,0) on the long arm
// along +x and (0,0,0.3) on the short arm along +z), raised to marker_height_m; it defines the world origin
// and axes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap::sim {

// Named points with a diameter, per frame.
struct PointTrack {
  std::vector<std::string> names;
  std::vector<double> diameters_m;
  std::vector<std::vector<Eigen::Vector3d>> frames;  // frames[f][i].
  int NumFrames() const { return static_cast<int>(frames.size()); }
};

struct WandOptions {
  std::vector<double> marker_positions_m = {0.0, 0.2, 0.5};
  int num_frames = 600;
  Eigen::Vector3d volume_min_m{-2.0, 0.2, -2.0};
  Eigen::Vector3d volume_max_m{2.0, 2.0, 2.0};
  double marker_diameter_m = 0.014;
  void Check() const;
};

struct LFrameOptions {
  std::vector<Eigen::Vector3d> points_m = {{0, 0, 0}, {0.2, 0, 0}, {0.6, 0, 0}, {0, 0, 0.3}};
  std::vector<std::string> names = {"lframe_origin", "lframe_x1", "lframe_x2", "lframe_z"};
  double marker_height_m = 0.007;  // Centre height above the floor (a 14 mm marker resting on it).
  int num_frames = 60;
  double marker_diameter_m = 0.014;
  void Check() const;
};

// Deterministic in `seed` (stream "wand").
PointTrack WandWave(const WandOptions& options, double frame_rate_hz, std::uint64_t seed);
PointTrack LFrame(const LFrameOptions& options);

}  // namespace mocap::sim
