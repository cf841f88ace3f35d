#include "reconstruct/labelled_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "core/triangulation.h"

namespace mocap {

void LabelledTriangulationOptions::Check() const {
  MOCAP_CHECK(min_weight >= 0 && min_weight <= 1, "min_weight must be in [0, 1], got " << min_weight);
  MOCAP_CHECK(max_reprojection_px > 0 && !std::isnan(max_reprojection_px),
              "max_reprojection_px must be positive, got " << max_reprojection_px);
  MOCAP_CHECK(min_num_cameras >= 2, "min_num_cameras must be >= 2, got " << min_num_cameras);
  MOCAP_CHECK(max_num_excluded_cameras >= -1,
              "max_num_excluded_cameras must be >= 0 or -1 (no limit), got " << max_num_excluded_cameras);
}

namespace {

struct PreparedView {
  TriangulationView view;
  Eigen::Vector2d pixel_px;
  const Camera* camera;
  int rig_camera;
};

// The pixel at which a camera sees a point: the full model with undistortion, the pinhole part without.
std::optional<Eigen::Vector2d> Reproject(const Camera& camera, const Eigen::Vector3d& point, bool undistort) {
  if (undistort) return camera.Project(point);
  const Eigen::Vector3d p = camera.cam_from_world * point;
  if (!(p.z() > 0)) return std::nullopt;
  return Eigen::Vector2d(camera.fx_px() * p.x() / p.z() + camera.cx_px(),
                         camera.fy_px() * p.y() / p.z() + camera.cy_px());
}

// The point of a subset of views and its mean reprojection error; std::nullopt when the DLT gives none.
std::optional<LabelledPoint> SolveSubset(std::span<const PreparedView> prepared, std::span<const int> subset,
                                         bool undistort, std::vector<TriangulationView>& scratch) {
  scratch.clear();
  for (int i : subset) scratch.push_back(prepared[i].view);
  const auto point = TriangulateWeightedDlt(scratch);
  if (!point) return std::nullopt;
  LabelledPoint result;
  result.position_in_world = *point;
  double sum_px = 0, sum_m = 0;
  for (int i : subset) {
    const PreparedView& v = prepared[i];
    const auto pixel = Reproject(*v.camera, *point, undistort);
    if (!pixel) return std::nullopt;
    const double error_px = (*pixel - v.pixel_px).norm();
    sum_px += error_px;
    sum_m += error_px * (v.camera->cam_from_world * *point).z() / v.camera->fx_px();
    result.cameras.Insert(v.rig_camera);
  }
  result.mean_reprojection_px = sum_px / static_cast<double>(subset.size());
  result.residual_m = sum_m / static_cast<double>(subset.size());
  return result;
}

}  // namespace

std::optional<LabelledPoint> TriangulateLabelledPoint(const CameraRig& rig,
                                                      std::span<const LabelledView> views,
                                                      const LabelledTriangulationOptions& options) {
  std::vector<PreparedView> prepared;
  for (const LabelledView& v : views) {
    MOCAP_CHECK(v.camera >= 0 && v.camera < rig.NumCameras(),
                "view camera " << v.camera << " is not in the rig");
    const Camera& camera = rig.cameras[v.camera];
    std::optional<TriangulationView> view;
    if (options.undistort) {
      view = TriangulationViewOf(camera, v.pixel_px);
    } else {
      view = TriangulationView{camera.cam_from_world,
                               {(v.pixel_px.x() - camera.cx_px()) / camera.fx_px(),
                                (v.pixel_px.y() - camera.cy_px()) / camera.fy_px()},
                               {camera.fx_px(), camera.fy_px()}};
    }
    if (!view) continue;  // Outside the region where the distortion inverts: no usable ray.
    view->weight = v.weight;
    prepared.push_back({*view, v.pixel_px, &camera, v.camera});
  }
  const int n = static_cast<int>(prepared.size());
  int max_excluded = n - options.min_num_cameras;
  if (options.max_num_excluded_cameras >= 0)
    max_excluded = std::min(max_excluded, options.max_num_excluded_cameras);
  std::vector<TriangulationView> scratch;
  std::vector<int> subset;
  for (int excluded = 0; excluded <= max_excluded; ++excluded) {
    // Every subset of n - excluded views, in lexicographic order of the excluded ones (the first of equals
    // wins): a selection mask with `excluded` trues, permuted.
    std::vector<bool> is_excluded(n, false);
    std::fill(is_excluded.end() - excluded, is_excluded.end(), true);
    std::optional<LabelledPoint> best;
    do {
      subset.clear();
      for (int i = 0; i < n; ++i) {
        if (!is_excluded[i]) subset.push_back(i);
      }
      auto point = SolveSubset(prepared, subset, options.undistort, scratch);
      if (point && (!best || point->mean_reprojection_px < best->mean_reprojection_px))
        best = std::move(point);
    } while (std::next_permutation(is_excluded.begin(), is_excluded.end()));
    if (best && best->mean_reprojection_px <= options.max_reprojection_px) return best;
  }
  return std::nullopt;
}

std::string LabelledTriangulationSummary::BriefReport() const {
  std::ostringstream s;
  s << StageSummary::BriefReport("labelled triangulation") << "; " << num_points << " points, " << num_gaps
    << " gaps over " << num_frames << " frames x " << num_labels << " labels; " << num_views_used
    << " views used, " << num_views_too_weak << " below the weight threshold, " << num_views_excluded
    << " excluded by the reprojection rule";
  return s.str();
}

LabelledTrajectories TriangulateLabelledTake(const Take& take, const CameraRig& rig,
                                             const LabelledTriangulationOptions& options,
                                             const std::string& take_name) {
  options.Check();
  const Stopwatch stopwatch;
  if (take.num_frames <= 0) throw Error(take_name, "", "the take has no frames");
  if (take.labels.empty()) throw Error(take_name, "", "the take has no labels (a labelled take is expected)");
  const bool any_labelled =
      std::any_of(take.observations.begin(), take.observations.end(),
                  [](const Observation2d& o) { return o.label != Observation2d::kUnlabelled; });
  if (!any_labelled) throw Error(take_name, "", "the take has no labelled observation");
  const CameraMapping mapping = MapTakeOntoRig(take.cameras, rig, take_name, MissingRigCameras::kAllow);

  const int num_labels = static_cast<int>(take.labels.size());
  LabelledTrajectories out;
  out.markers = MarkerTrajectories(take.labels, take.num_frames, take.frame_rate_hz);
  out.mean_reprojection_px.assign(static_cast<std::size_t>(take.num_frames) * num_labels, 0.0);
  LabelledTriangulationSummary& summary = out.summary;
  summary.num_frames = take.num_frames;
  summary.num_labels = num_labels;

  std::vector<std::vector<LabelledView>> views_of_label(num_labels);
  for (int frame = 0; frame < take.num_frames; ++frame) {
    for (auto& v : views_of_label) v.clear();
    for (const Observation2d& o : take.observations.Frame(frame)) {
      if (o.label == Observation2d::kUnlabelled) continue;
      if (o.weight < options.min_weight) {
        ++summary.num_views_too_weak;
        continue;
      }
      const int camera = mapping.rig_from_take[o.camera];
      for (const LabelledView& v : views_of_label[o.label]) {
        if (v.camera == camera) {
          throw Error(take_name, "frame " + std::to_string(frame) + ", camera " + take.cameras[o.camera],
                      "label '" + take.labels[o.label] + "' observed twice");
        }
      }
      views_of_label[o.label].push_back({camera, o.pixel_px, o.weight});
      ++summary.num_views_used;
    }
    for (int label = 0; label < num_labels; ++label) {
      const auto& views = views_of_label[label];
      if (views.empty()) continue;
      const auto point = TriangulateLabelledPoint(rig, views, options);
      if (!point) {
        ++summary.num_gaps;
        continue;
      }
      ++summary.num_points;
      summary.num_views_excluded += static_cast<long long>(views.size()) - point->cameras.Size();
      out.markers.Set(frame, label, {point->position_in_world, point->residual_m, point->cameras});
      out.mean_reprojection_px[static_cast<std::size_t>(frame) * num_labels + label] =
          point->mean_reprojection_px;
    }
  }
  summary.elapsed_s = stopwatch.ElapsedS();
  if (summary.num_points == 0) {
    summary.termination = Termination::kFailed;
    summary.message = "no label could be triangulated (too few confident views, or none within " +
                      std::to_string(options.max_reprojection_px) + " px)";
  } else {
    summary.termination = Termination::kConverged;
  }
  return out;
}

}  // namespace mocap
