#include "apps/calibration_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "apps/histogram.h"

namespace mocap::apps {

namespace {

constexpr double kWindowMargin = 0.08;     // Of the larger extent, around everything drawn.
constexpr double kOpticalAxisShare = 0.1;  // Length of a camera's axis line, of the larger extent.

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

struct View {
  int horizontal, vertical;  // World axes (0 x, 1 y, 2 z).
  bool vertical_down;        // The vertical axis grows downwards.
  std::string title, x_label, y_label;
};

PlotPanel LayoutPanel(const View& view, const CameraRig& rig, const std::vector<Eigen::Vector3d>& points,
                      const std::vector<Eigen::Vector3d>& centres, const std::vector<Eigen::Vector3d>& axes,
                      double axis_length_m) {
  PlotPanel panel;
  panel.title = view.title;
  panel.x_label = view.x_label;
  panel.y_label = view.y_label;
  panel.equal_scale = true;
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  auto extend = [&](const Eigen::Vector3d& p) {
    const double u[2] = {p[view.horizontal], p[view.vertical]};
    for (int i = 0; i < 2; ++i) lo[i] = std::min(lo[i], u[i]), hi[i] = std::max(hi[i], u[i]);
  };
  for (const Eigen::Vector3d& p : points) extend(p);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    extend(centres[k]);
    extend(centres[k] + axis_length_m * axes[k]);
  }
  if (!(lo[0] <= hi[0])) lo[0] = lo[1] = -1, hi[0] = hi[1] = 1;  // Nothing to draw.
  const double margin = kWindowMargin * std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-3});
  panel.x_min = lo[0] - margin;
  panel.x_max = hi[0] + margin;
  panel.y_min = view.vertical_down ? hi[1] + margin : lo[1] - margin;
  panel.y_max = view.vertical_down ? lo[1] - margin : hi[1] + margin;

  PlotPoints sweep{{}, {}, kPlotLightBlue, 0.25};
  for (const Eigen::Vector3d& p : points) {
    sweep.x.push_back(p[view.horizontal]);
    sweep.y.push_back(p[view.vertical]);
  }
  panel.points.push_back(std::move(sweep));
  PlotSegments lines{{}, {}, {}, {}, kPlotRed, 2};
  PlotPoints cameras{{}, {}, kPlotRed, 0.8};
  const double name_offset = 0.015 * (panel.x_max - panel.x_min);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const Eigen::Vector3d& c = centres[k];
    const Eigen::Vector3d tip = c + axis_length_m * axes[k];
    lines.x0.push_back(c[view.horizontal]);
    lines.y0.push_back(c[view.vertical]);
    lines.x1.push_back(tip[view.horizontal]);
    lines.y1.push_back(tip[view.vertical]);
    cameras.x.push_back(c[view.horizontal]);
    cameras.y.push_back(c[view.vertical]);
    // Names point inwards, so that the window's edge does not cut them.
    const bool right_half = c[view.horizontal] > 0.5 * (panel.x_min + panel.x_max);
    panel.texts.push_back({c[view.horizontal] + (right_half ? -name_offset : name_offset), c[view.vertical],
                           rig.cameras[k].name, kPlotBlack, right_half ? 1.0 : 0.0});
  }
  panel.segments.push_back(std::move(lines));
  panel.points.push_back(std::move(cameras));
  return panel;
}

}  // namespace

PlotFigure CameraLayoutFigure(const CameraRig& rig, const std::vector<Eigen::Vector3d>& points_in_world,
                              const std::string& points_name) {
  std::vector<Eigen::Vector3d> centres, axes;
  double extent = 0;
  for (const Camera& c : rig.cameras) {
    const Rigid3d world_from_cam = c.cam_from_world.Inverse();
    centres.push_back(world_from_cam.translation);
    axes.push_back(world_from_cam.rotation * Eigen::Vector3d::UnitZ());
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (const std::vector<Eigen::Vector3d>* set : {&std::as_const(centres), &points_in_world})
    for (const Eigen::Vector3d& p : *set) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (lo.x() <= hi.x()) extent = (hi - lo).maxCoeff();
  const double axis_length_m = kOpticalAxisShare * std::max(extent, 1e-3);
  const std::string what = std::to_string(rig.NumCameras()) +
                           (rig.NumCameras() == 1 ? " camera, " : " cameras, ") + points_name + " (" +
                           std::to_string(points_in_world.size()) + " points)";
  PlotFigure figure;
  figure.width_px = 1600;
  figure.height_px = 800;
  figure.columns = 2;
  figure.rows = 1;
  figure.text_scale = 0.7;
  figure.panels.push_back(LayoutPanel({0, 2, true, "From above: " + what, "x (m)", "z (m)"}, rig,
                                      points_in_world, centres, axes, axis_length_m));
  figure.panels.push_back(LayoutPanel({0, 1, false, "From the side: " + what, "x (m)", "y (m)"}, rig,
                                      points_in_world, centres, axes, axis_length_m));
  return figure;
}

PlotFigure ReprojectionHistogramsFigure(const std::vector<CameraResiduals>& cameras) {
  PlotFigure figure;
  const int n = std::max(1, static_cast<int>(cameras.size()));
  figure.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  figure.rows = (n + figure.columns - 1) / figure.columns;
  figure.width_px = std::max(640, 400 * figure.columns);
  figure.height_px = std::max(480, 300 * figure.rows);
  // One x range for all panels, so that cameras compare at a glance.
  float largest = 0;
  for (const CameraResiduals& c : cameras)
    for (const float r : c.residuals_px)
      if (std::isfinite(r)) largest = std::max(largest, r);
  const double x_max = largest > 0 ? largest : 1;
  for (const CameraResiduals& c : cameras) {
    const Histogram h = BinValues(c.residuals_px, 0, x_max, kReprojectionHistogramBins);
    PlotPanel panel;
    panel.title =
        c.name + ": RMS " + Fixed(c.rms_px, 3) + " px, " + std::to_string(c.residuals_px.size()) + " points";
    panel.x_label = "reprojection error (px)";
    panel.y_label = "count";
    panel.x_min = 0;
    panel.x_max = x_max;
    panel.y_min = 0;
    panel.y_max = std::max(1.0, 1.1 * h.MaxCount());
    panel.bars.push_back(
        {h.edges, std::vector<double>(h.counts.begin(), h.counts.end()), kPlotLightBlue, kPlotBlue});
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

std::vector<std::string> WriteCalibrationFigures(const std::filesystem::path& folder, const CameraRig& rig,
                                                 const std::vector<Eigen::Vector3d>& points_in_world,
                                                 const std::string& points_name,
                                                 const std::vector<CameraResiduals>& cameras) {
  WritePlotPng(folder / kCameraLayoutPng, CameraLayoutFigure(rig, points_in_world, points_name));
  WritePlotPng(folder / kReprojectionHistogramsPng, ReprojectionHistogramsFigure(cameras));
  return {kCameraLayoutPng, kReprojectionHistogramsPng};
}

}  // namespace mocap::apps
