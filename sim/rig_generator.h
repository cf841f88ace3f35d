// sim/rig_generator.h — synthetic camera rigs: cameras on one or two rings around the capture volume, each
// aimed at a point near the volume's centre, with intrinsics and Brown distortion drawn from ranges (seeded).
//
// Camera i of ring r sits at azimuth 2 pi (i + 0.5 r) / n_r + jitter, at the ring's radius and height, and
// looks at `aim_point_m` (plus a small random offset). The look-at frame: z = unit(aim - centre), x = unit(z
// x up), y = z x x (y points down in the image, as the camera convention wants). Cameras are named cam01,
// cam02, ... in ring order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_rig.h"

namespace mocap::sim {

struct Range {
  double lo = 0, hi = 0;  // Uniform in [lo, hi]; lo == hi gives exactly lo.
};

struct RingOptions {
  double radius_m = 5.0;
  double height_m = 2.5;
  double fraction = 1.0;  // Share of the cameras on this ring (normalised over the rings).
};

struct RigOptions {
  int num_cameras = 12;
  std::vector<RingOptions> rings = {{5.0, 2.6, 0.5}, {4.5, 1.2, 0.5}};
  Eigen::Vector3d aim_point_m{0, 0.9, 0};
  double aim_jitter_m = 0.15;  // Random offset of each camera's aim point (uniform per axis).
  double azimuth_jitter_deg = 5;
  int width_px = 1920, height_px = 1080;
  Range fx_px{1300, 1500};  // fy = fx * (1 + aspect), aspect uniform in +-aspect_jitter.
  double aspect_jitter = 0.002;
  Range principal_offset_px{-15, 15};  // Of cx, cy from the image centre ((w - 1) / 2, (h - 1) / 2).
  Range k1{-0.12, -0.02}, k2{0.0, 0.08}, p1{-0.001, 0.001}, p2{-0.001, 0.001}, k3{0, 0};
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

// Deterministic in `seed` (stream "rig", see sim/random.h).
CameraRig GenerateRig(const RigOptions& options, std::uint64_t seed);

// A camera at `centre_in_world` looking at `target_in_world`, world up +y. Throws when they coincide or the
// view direction is vertical.
Rigid3d LookAt(const Eigen::Vector3d& centre_in_world, const Eigen::Vector3d& target_in_world);

// Problems of a rig relative to a capture volume (an axis-aligned box): cameras inside the volume, and
// cameras that see no part of it (none of its 27 corner, edge-midpoint, face-centre and centre points
// projects into the image from in front). One human-readable warning per problem, naming the camera.
std::vector<std::string> RigWarnings(const CameraRig& rig, const Eigen::Vector3d& volume_min_m,
                                     const Eigen::Vector3d& volume_max_m);

}  // namespace mocap::sim
