#include "reconstruct/robust_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"

namespace mocap {

void RobustTriangulationOptions::Check() const {
  MOCAP_CHECK(max_reprojection_px > 0, "max_reprojection_px must be positive");
  MOCAP_CHECK(min_views >= 2, "min_views must be at least 2");
  MOCAP_CHECK(min_ray_angle_deg >= 0 && min_ray_angle_deg < 180, "min_ray_angle_deg must be in [0, 180)");
  MOCAP_CHECK(min_two_view_angle_deg >= 0 && min_two_view_angle_deg < 180,
              "min_two_view_angle_deg must be in [0, 180)");
}

double ReprojectionErrorPx(const TriangulationView& view, const Eigen::Vector3d& point_in_world) {
  const Eigen::Vector3d p = view.cam_from_world * point_in_world;
  if (!(p.z() > 0)) return std::numeric_limits<double>::infinity();
  return view.pixels_per_unit.cwiseProduct(p.head<2>() / p.z() - view.normalized_xy).norm();
}

std::optional<RobustTriangulation> TriangulateRobustly(std::span<const TriangulationView> views,
                                                       const RobustTriangulationOptions& options,
                                                       const std::optional<Eigen::Vector3d>& start) {
  std::vector<int> kept(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) kept[i] = static_cast<int>(i);
  std::vector<TriangulationView> subset(views.begin(), views.end());
  std::optional<Eigen::Vector3d> point;
  std::optional<Eigen::Vector3d> previous;
  while (static_cast<int>(kept.size()) >= options.min_views) {
    // After a view is dropped, the last point (without its worst view's pull) is a good start.
    point = previous ? RefineTriangulation(subset, *previous)
            : start  ? RefineTriangulation(subset, *start)
                     : Triangulate(subset);
    if (!point && (previous || start)) point = Triangulate(subset);  // The start was behind a camera.
    if (!point) return std::nullopt;
    int worst = -1;
    double worst_px = options.max_reprojection_px;
    for (std::size_t i = 0; i < subset.size(); ++i) {
      const double e = ReprojectionErrorPx(subset[i], *point);
      if (e > worst_px) worst = static_cast<int>(i), worst_px = e;
    }
    if (worst < 0) break;
    kept.erase(kept.begin() + worst);
    subset.erase(subset.begin() + worst);
    previous = point;
    point.reset();
  }
  if (!point) return std::nullopt;
  RobustTriangulation out;
  out.point_in_world = *point;
  out.views = kept;
  double sum_px = 0, sum_m = 0, widest = 0;
  std::vector<Eigen::Vector3d> rays;  // Unit directions in the world.
  for (const TriangulationView& v : subset) {
    const double e = ReprojectionErrorPx(v, *point);
    sum_px += e * e;
    const Eigen::Vector3d ray_in_cam =
        Eigen::Vector3d(v.normalized_xy.x(), v.normalized_xy.y(), 1).normalized();
    const Eigen::Vector3d p = v.cam_from_world * *point;
    sum_m += p.cross(ray_in_cam).squaredNorm();  // Distance of the point from the ray, squared.
    rays.push_back(v.cam_from_world.rotation.conjugate() * ray_in_cam);
  }
  for (std::size_t i = 0; i < rays.size(); ++i) {
    for (std::size_t j = i + 1; j < rays.size(); ++j)
      // The angle between the lines: opposite cameras look along one line and fix depth no better than
      // parallel ones.
      widest = std::max(widest, std::atan2(rays[i].cross(rays[j]).norm(), std::abs(rays[i].dot(rays[j]))));
  }
  out.rms_reprojection_px = std::sqrt(sum_px / subset.size());
  out.residual_m = std::sqrt(sum_m / subset.size());
  out.near_parallel = widest < DegToRad(options.min_ray_angle_deg);
  if (subset.size() == 2 && widest < DegToRad(options.min_two_view_angle_deg)) return std::nullopt;
  return out;
}

}  // namespace mocap
