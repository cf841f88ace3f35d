// reconstruct/frame_blobs.h — one frame's blobs ready for correspondence: each blob's rig camera, its
// undistorted view (core/triangulation.h) and whether a 3-D point has claimed it yet, grouped by camera.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "core/camera_rig.h"
#include "core/observation.h"
#include "core/triangulation.h"

namespace mocap {

struct FrameBlob {
  int camera = 0;               // Rig camera index.
  std::size_t observation = 0;  // Index of the blob in the take's observations.
  TriangulationView view;
  bool free = true;  // Not claimed by a point.
};

// A camera's pose as a matrix, and its focal lengths: projecting a point costs 15 multiply-adds.
struct CameraProjection {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // cam_from_world.
  Eigen::Vector3d translation{0, 0, 0};
  Eigen::Vector2d pixels_per_unit{1, 1};
};

struct FrameBlobs {
  std::vector<FrameBlob> blobs;
  // Indices into blobs, per rig camera, in increasing normalised x (so that the blobs near a projection are
  // found by bisection).
  std::vector<std::vector<int>> by_camera;
  std::vector<CameraProjection> cameras;  // Per rig camera.
  int num_not_undistorted = 0;            // Blobs outside their camera's invertible region: left out.
};

// rig_from_take maps take camera indices onto rig cameras (core/camera_mapping.h), -1 for none (blobs of such
// a camera are left out). first_observation is the take index of frame_observations[0].
FrameBlobs MakeFrameBlobs(std::span<const Observation2d> frame_observations, std::size_t first_observation,
                          const CameraRig& rig, std::span<const int> rig_from_take);

// Calls visit(blob index, error px) for every blob of the camera (free or not) within gate_px of the point's
// projection; nothing when the point is behind the camera.
template <typename Visit>
void ForEachBlobNear(const FrameBlobs& frame, int camera, const Eigen::Vector3d& point_in_world,
                     double gate_px, Visit&& visit) {
  const CameraProjection& c = frame.cameras[camera];
  const Eigen::Vector3d p = c.rotation * point_in_world + c.translation;
  if (!(p.z() > 0)) return;
  const Eigen::Vector2d xy = p.head<2>() / p.z();
  const double gate_x = gate_px / c.pixels_per_unit.x();
  const std::vector<int>& order = frame.by_camera[camera];
  auto it = std::lower_bound(order.begin(), order.end(), xy.x() - gate_x,
                             [&](int i, double x) { return frame.blobs[i].view.normalized_xy.x() < x; });
  for (; it != order.end(); ++it) {
    const Eigen::Vector2d& b = frame.blobs[*it].view.normalized_xy;
    if (b.x() > xy.x() + gate_x) break;
    const double e = c.pixels_per_unit.cwiseProduct(b - xy).norm();
    if (e < gate_px) visit(*it, e);
  }
}

// Index into frame.blobs of the camera's free blob nearest to the point's projection within gate_px; -1 when
// none is.
int NearestFreeBlob(const FrameBlobs& frame, int camera, const Eigen::Vector3d& point_in_world,
                    double gate_px);

}  // namespace mocap
