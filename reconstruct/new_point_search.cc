#include "reconstruct/new_point_search.h"

#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/rotation_vector.h"

namespace mocap {

void NewPointSearchOptions::Check() const {
  MOCAP_CHECK(epipolar_gate_px > 0, "epipolar_gate_px must be positive");
  MOCAP_CHECK(reprojection_gate_px > 0, "reprojection_gate_px must be positive");
  MOCAP_CHECK(min_cameras >= 2, "min_cameras must be at least 2");
  triangulation.Check();
}

EpipolarGeometry::EpipolarGeometry(const CameraRig& rig) : n_(rig.NumCameras()) {
  essential_.resize(static_cast<std::size_t>(n_) * n_, Eigen::Matrix3d::Zero());
  for (int a = 0; a < n_; ++a) {
    for (int b = 0; b < n_; ++b) {
      if (a == b) continue;
      const Rigid3d b_from_a = rig.cameras[b].cam_from_world * rig.cameras[a].cam_from_world.Inverse();
      const Eigen::Vector3d& t = b_from_a.translation;
      essential_[a * n_ + b] = CrossMatrix(t) * b_from_a.rotation.toRotationMatrix();
    }
  }
}

std::vector<FoundPoint> FindNewPoints(FrameBlobs& frame, const EpipolarGeometry& epipolar,
                                      const NewPointSearchOptions& options) {
  std::vector<FoundPoint> found;
  const int n = static_cast<int>(frame.by_camera.size());
  std::vector<TriangulationView> views;
  std::vector<int> support;
  std::optional<FoundPoint> best;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const Eigen::Matrix3d& e = epipolar.Essential(a, b);
      for (int ia : frame.by_camera[a]) {
        if (!frame.blobs[ia].free) continue;
        const FrameBlob& blob_a = frame.blobs[ia];
        const Eigen::Vector3d line = e * blob_a.view.normalized_xy.homogeneous();
        const double line_norm = line.head<2>().norm();
        if (!(line_norm > 0)) continue;
        for (int ib : frame.by_camera[b]) {
          const FrameBlob& blob_b = frame.blobs[ib];
          if (!blob_b.free) continue;
          // Distance of b's blob from a's epipolar line, in b's pixels (its larger focal length).
          const double distance_px = std::abs(blob_b.view.normalized_xy.homogeneous().dot(line)) / line_norm *
                                     blob_b.view.pixels_per_unit.maxCoeff();
          if (distance_px > options.epipolar_gate_px) continue;
          const TriangulationView pair[] = {blob_a.view, blob_b.view};
          const auto candidate = TriangulateDlt(pair);
          if (!candidate) continue;
          support = {ia, ib};
          for (int c = 0; c < n; ++c) {
            if (c == a || c == b) continue;
            const int i = NearestFreeBlob(frame, c, *candidate, options.reprojection_gate_px);
            if (i >= 0) support.push_back(i);
          }
          if (static_cast<int>(support.size()) < options.min_cameras) continue;
          views.clear();
          for (int i : support) views.push_back(frame.blobs[i].view);
          RobustTriangulationOptions triangulation = options.triangulation;
          triangulation.min_views = std::max(triangulation.min_views, options.min_cameras);
          const auto point = TriangulateRobustly(views, triangulation);
          if (!point) continue;
          // The best of a's candidates: most cameras, then the least reprojection error.
          const bool better = !best || point->views.size() > best->triangulation.views.size() ||
                              (point->views.size() == best->triangulation.views.size() &&
                               point->rms_reprojection_px < best->triangulation.rms_reprojection_px);
          if (!better) continue;
          best = FoundPoint{*point, {}};
          for (int v : point->views) best->blobs.push_back(support[v]);
        }
        if (!best) continue;
        for (int i : best->blobs) frame.blobs[i].free = false;
        found.push_back(std::move(*best));
        best.reset();
      }
    }
  }
  return found;
}

}  // namespace mocap
