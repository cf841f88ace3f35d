#include "reconstruct/frame_blobs.h"

#include "reconstruct/robust_triangulation.h"

namespace mocap {

FrameBlobs MakeFrameBlobs(std::span<const Observation2d> frame_observations, std::size_t first_observation,
                          const CameraRig& rig, std::span<const int> rig_from_take) {
  FrameBlobs out;
  out.by_camera.resize(rig.NumCameras());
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
  return out;
}

int NearestFreeBlob(const FrameBlobs& frame, int camera, const Eigen::Vector3d& point_in_world,
                    double gate_px) {
  int best = -1;
  double best_px = gate_px;
  for (int i : frame.by_camera[camera]) {
    const FrameBlob& b = frame.blobs[i];
    if (!b.free) continue;
    const double e = ReprojectionErrorPx(b.view, point_in_world);
    if (e < best_px) best = i, best_px = e;
  }
  return best;
}

}  // namespace mocap
