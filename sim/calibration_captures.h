// sim/calibration_captures.h — the calibration objects of a capture session, as moving 3-D points that go
// through the same observation synthesis as the subject's markers.
//
// Wand wave: a rigid wand with collinear markers at distances `marker_positions_m` from its first marker,
// waved as a lab waves it: for duration_s (tens of seconds) the operator walks the volume while waving the
// wand up and down and turning it, so that every camera sees it over its whole image; the take keeps
// num_frames frames spread evenly over the wave (its frame rate num_frames / duration_s, as calibration
// software keeps a subset of the wave's frames). At time t (seconds), with u_i and the phases random:
//   centre(t) = volume centre + half extent .* sin(2 pi f_i t + phi_i),
//   f = (0.05, 0.25, 0.0667) Hz .* (1 + 0.1 u_i)      (walking across x and z, waving along y),
//   azimuth 2 pi (0.333 Hz) t + phi, elevation 0.7 sin(2 pi (0.2 Hz) t + phi'),
// about 0.6-1.1 m/s of walking and waving. (A wave of a few seconds along one slow loop leaves half of some
// cameras' images empty, and their principal points and orientations as uncertain as that coverage.)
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
  double duration_s = 60;
  Eigen::Vector3d volume_min_m{-2.0, 0.2, -2.0};
  Eigen::Vector3d volume_max_m{2.0, 2.0, 2.0};
  double marker_diameter_m = 0.014;
  void Check() const;
};

struct LFrameOptions {
  std::vector<Eigen::Vector3d> points_m = {{0, 0, 0}, {0.2, 0, 0}, {0.6, 0, 0}, {0, 0, 0.3}};
  std::vector<std::string> names = {"lframe_origin", "lframe_x1", "lframe_x2", "lframe_z"};
  double marker_height_m = 0.007;  // Centre height above the floor (a 14 mm marker resting on it).
  int num_frames = 600;            // 5 s at 120 Hz: the static capture that sets the origin is averaged.
  double marker_diameter_m = 0.014;
  void Check() const;
};

// Deterministic in `seed` (stream "wand"). Its frames are num_frames / duration_s apart.
PointTrack WandWave(const WandOptions& options, std::uint64_t seed);
double WandFrameRateHz(const WandOptions& options);
PointTrack LFrame(const LFrameOptions& options);

}  // namespace mocap::sim
