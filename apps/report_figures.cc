#include "apps/report_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace mocap::apps {

namespace {

constexpr double kAngleMarginDeg = 5;
const PlotColour kLeftColour{40, 90, 200}, kRightColour{200, 30, 30};

}  // namespace

int MarkerCoverage::Count(int marker, SampleState state) const {
  const auto begin = states.begin() + static_cast<std::ptrdiff_t>(marker) * num_frames;
  return static_cast<int>(std::count(begin, begin + num_frames, state));
}

MarkerCoverage CoverageOf(const MarkerTrajectories& markers) {
  MarkerCoverage c;
  c.marker_names = markers.MarkerNames();
  c.num_frames = markers.NumFrames();
  c.states.resize(static_cast<std::size_t>(markers.NumMarkers()) * c.num_frames);
  for (int m = 0; m < markers.NumMarkers(); ++m)
    for (int f = 0; f < c.num_frames; ++f) {
      const auto& s = markers.At(f, m);
      c.states[static_cast<std::size_t>(m) * c.num_frames + f] = !s          ? SampleState::kMissing
                                                                 : s->filled ? SampleState::kFilled
                                                                             : SampleState::kMeasured;
    }
  return c;
}

PlotFigure CoverageFigure(const MarkerCoverage& coverage, const std::string& take) {
  const int markers = static_cast<int>(coverage.marker_names.size());
  MOCAP_CHECK(markers > 0 && coverage.num_frames > 0,
              "coverage of take '" << take << "': no markers or frames");
  const int block = (coverage.num_frames + kMaxCoverageColumns - 1) / kMaxCoverageColumns;
  PlotImage image;
  image.rows = markers;
  image.cols = (coverage.num_frames + block - 1) / block;
  image.values.assign(static_cast<std::size_t>(image.rows) * image.cols, 0);
  for (int m = 0; m < markers; ++m)
    for (int f = 0; f < coverage.num_frames; ++f) {
      double& v = image.values[static_cast<std::size_t>(m) * image.cols + f / block];
      v = std::max(
          v, static_cast<double>(coverage.states[static_cast<std::size_t>(m) * coverage.num_frames + f]));
    }
  image.x_min = -0.5;
  image.x_max = image.cols * block - 0.5;
  image.y_min = -0.5;
  image.y_max = markers - 0.5;
  image.value_min = 0;
  image.value_max = 2;
  image.colour_map = {{40, 160, 60}, {240, 160, 0}, {200, 30, 30}};
  image.colour_bar_label = "0 measured, 1 gap-filled, 2 missing";
  if (block > 1) image.colour_bar_label += " (worst of " + std::to_string(block) + " frames)";
  PlotPanel panel;
  panel.title = "Marker coverage of " + take;
  panel.x_label = "frame";
  panel.y_label = "marker (index, see the table)";
  panel.x_min = -0.5;
  panel.x_max = coverage.num_frames - 0.5;
  panel.y_min = -0.5;
  panel.y_max = markers - 0.5;
  panel.images.push_back(std::move(image));
  PlotFigure figure;
  figure.width_px = 1000;
  figure.height_px = std::clamp(200 + 12 * markers, 400, 1000);
  figure.panels.push_back(std::move(panel));
  return figure;
}

double TwistAngleRad(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const double along = q.vec().dot(axis);
  double angle = 2 * std::atan2(along, q.w());  // In (-2 pi, 2 pi]: q and -q are the same rotation.
  if (angle > std::numbers::pi) angle -= 2 * std::numbers::pi;
  if (angle <= -std::numbers::pi) angle += 2 * std::numbers::pi;
  return angle;
}

std::vector<AngleCurve> JointAngleCurves(const KinematicModel& model, const Motion& motion,
                                         const std::vector<std::string>& joints) {
  std::vector<AngleCurve> curves;
  const std::vector<std::string>& names = motion.JointNames();
  for (const std::string& name : joints) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) continue;
    const int j = static_cast<int>(it - names.begin());
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
    if (const std::optional<int> k = model.JointIndex(name);
        k && model.joint(*k).type == JointType::kHinge && !model.joint(*k).axes.empty())
      axis = model.joint(*k).axes.front().normalized();
    AngleCurve curve{name, {}};
    for (int f = 0; f < motion.NumFrames(); ++f)
      curve.angle_deg.push_back(TwistAngleRad(motion.LocalRotation(f, j), axis) * 180 / std::numbers::pi);
    curves.push_back(std::move(curve));
  }
  return curves;
}

PlotFigure JointAngleFigure(const std::vector<AngleCurve>& curves, double frame_rate_hz,
                            const std::string& take) {
  MOCAP_CHECK(frame_rate_hz > 0, "joint angles of take '" << take << "': frame rate must be positive");
  PlotFigure figure;
  figure.width_px = 1000;
  for (const char* joint : {"hip", "knee", "elbow"}) {
    PlotPanel panel;
    panel.title = std::string(joint) + " angles of " + take;
    panel.x_label = "time (s)";
    panel.y_label = std::string(joint) + " (deg)";
    panel.legend = true;
    double lo = HUGE_VAL, hi = -HUGE_VAL, t_max = 0;
    for (const char* side : {"l_", "r_"}) {
      const auto it = std::find_if(curves.begin(), curves.end(),
                                   [&](const AngleCurve& c) { return c.joint == std::string(side) + joint; });
      if (it == curves.end() || it->angle_deg.empty()) continue;
      PlotLine line;
      line.name = it->joint;
      line.colour = side[0] == 'l' ? kLeftColour : kRightColour;
      line.width = 2;
      for (std::size_t f = 0; f < it->angle_deg.size(); ++f) {
        line.x.push_back(f / frame_rate_hz);
        line.y.push_back(it->angle_deg[f]);
        lo = std::min(lo, it->angle_deg[f]);
        hi = std::max(hi, it->angle_deg[f]);
      }
      t_max = std::max(t_max, line.x.back());
      if (line.x.size() == 1) line.x.push_back(line.x.front()), line.y.push_back(line.y.front());
      panel.lines.push_back(std::move(line));
    }
    if (panel.lines.empty()) continue;
    panel.x_min = 0;
    panel.x_max = t_max > 0 ? t_max : 1 / frame_rate_hz;
    panel.y_min = lo - kAngleMarginDeg;
    panel.y_max = hi + kAngleMarginDeg * 3;  // Room for the legend.
    figure.panels.push_back(std::move(panel));
  }
  MOCAP_CHECK(!figure.panels.empty(), "joint angles of take '" << take << "': no hip, knee or elbow joints");
  figure.rows = static_cast<int>(figure.panels.size());
  figure.height_px = 300 * figure.rows;
  return figure;
}

}  // namespace mocap::apps
