// reconstruct/frame_blobs.h — one frame's blobs ready for correspondence: each blob's rig camera, its
// undistorted view (core/triangulation.h) and whether a 3-D point has claimed it yet, grouped by camera.
#pragma once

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

struct FrameBlobs {
  std::vector<FrameBlob> blobs;
  std::vector<std::vector<int>> by_camera;  // Indices into blobs, per rig camera.
  int num_not_undistorted = 0;              // Blobs outside their camera's invertible region: left out.
};

// rig_from_take maps take camera indices onto rig cameras (core/camera_mapping.h), -1 for none (blobs of such
// a camera are left out). first_observation is the take index of frame_observations[0].
FrameBlobs MakeFrameBlobs(std::span<const Observation2d> frame_observations, std::size_t first_observation,
                          const CameraRig& rig, std::span<const int> rig_from_take);

// Index into frame.blobs of the camera's free blob nearest to the point's projection within gate_px; -1 when
// none is.
int NearestFreeBlob(const FrameBlobs& frame, int camera, const Eigen::Vector3d& point_in_world,
                    double gate_px);

}  // namespace mocap
