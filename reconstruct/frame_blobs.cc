#include "reconstruct/frame_blobs.h"

#include <algorithm>

namespace mocap {

FrameBlobs MakeFrameBlobs(std::span<const Observation2d> frame_observations, std::size_t first_observation,
                          const CameraRig& rig, std::span<const int> rig_from_take) {
  FrameBlobs out;
  out.by_camera.resize(rig.NumCameras());
  for (const Camera& c : rig.cameras) {
    out.cameras.push_back(
        {c.cam_from_world.rotation.toRotationMatrix(), c.cam_from_world.translation, {c.fx_px(), c.fy_px()}});
  }
  out.blobs.reserve(frame_observations.size());
  for (std::size_t i = 0; i < frame_observations.size(); ++i) {
    const Observation2d& o = frame_observations[i];
    const int camera = o.camera < rig_from_take.size() ? rig_from_take[o.camera] : -1;
    if (camera < 0) continue;
    const auto view = TriangulationViewOf(rig.cameras[camera], o.pixel_px);
    if (!view) {
      ++out.num_not_undistorted;
      continue;
    }
    out.by_camera[camera].push_back(static_cast<int>(out.blobs.size()));
    out.blobs.push_back({camera, first_observation + i, *view, true});
  }
  for (std::vector<int>& order : out.by_camera) {
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return out.blobs[a].view.normalized_xy.x() < out.blobs[b].view.normalized_xy.x();
    });
  }
  return out;
}

int NearestFreeBlob(const FrameBlobs& frame, int camera, const Eigen::Vector3d& point_in_world,
                    double gate_px) {
  int best = -1;
  double best_px = gate_px;
  ForEachBlobNear(frame, camera, point_in_world, gate_px, [&](int i, double e) {
    if (frame.blobs[i].free && e < best_px) best = i, best_px = e;
  });
  return best;
}

}  // namespace mocap
