#include "ik/measured_scaling.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "core/configuration.h"
#include "core/error.h"
#include "ik/pose_solver.h"

namespace mocap {

MeasuredScaling ScaleFromSetup(const KinematicModel& generic, const MarkerTrajectories& static_trial,
                               const OsimScaleSetup& setup, const std::string& setup_name,
                               const std::string& static_name) {
  MeasuredScaling out;
  out.segment_scale.assign(generic.NumJoints(), 1.0);
  out.source.assign(generic.NumJoints(), "unscaled");
  std::vector<int> frames;
  for (int f = 0; f < static_trial.NumFrames(); ++f) {
    const double t = f / static_trial.FrameRateHz();
    if (t >= setup.start_time_s - 1e-9 && t <= setup.end_time_s + 1e-9) frames.push_back(f);
  }
  out.num_static_frames = static_cast<int>(frames.size());
  if (frames.empty())
    throw Error(static_name, "",
                "no frame in the scale setup's time range " + std::to_string(setup.start_time_s) + "-" +
                    std::to_string(setup.end_time_s) + " s");
  const std::vector<Eigen::Vector3d> model_markers = ModelMarkerPositions(generic, Neutral(generic));
  // -1 for a body the model lacks, listed once.
  const auto body_of = [&](const std::string& body) {
    const auto j = generic.JointIndex(body);
    if (!j &&
        std::find(out.skipped_bodies.begin(), out.skipped_bodies.end(), body) == out.skipped_bodies.end())
      out.skipped_bodies.push_back(body);
    return j ? *j : -1;
  };
  const auto model_marker = [&](const std::string& name, const std::string& place) {
    const auto i = generic.MarkerIndex(name);
    if (!i) throw Error(setup_name, place, "the model has no marker '" + name + "'");
    return model_markers[*i];
  };
  const auto static_marker = [&](const std::string& name, const std::string& place) {
    const auto m = static_trial.IndexOf(name);
    if (!m) throw Error(static_name, place, "no marker '" + name + "' (the scale setup measures it)");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const int f : frames)
      if (const auto& s = static_trial.At(f, *m)) sum += s->position_in_world, ++n;
    if (n == 0) throw Error(static_name, place, "marker '" + name + "' is missing in the time range");
    return Eigen::Vector3d(sum / n);
  };
  for (const OsimScaleMeasurement& m : setup.measurements) {
    const std::string place = "MeasurementSet/" + m.name;
    MeasuredScaleFactor factor{m.name, 0, {}, {}};
    for (const auto& [a, b] : m.marker_pairs) {
      const double model_m = (model_marker(a, place) - model_marker(b, place)).norm();
      if (!(model_m > 0))
        throw Error(setup_name, place, "markers " + a + " and " + b + " coincide in the model");
      const double static_m = (static_marker(a, place) - static_marker(b, place)).norm();
      factor.model_distance_m.push_back(model_m);
      factor.static_distance_m.push_back(static_m);
      factor.factor += static_m / model_m;
    }
    factor.factor /= static_cast<double>(m.marker_pairs.size());
    out.measurements.push_back(std::move(factor));
  }
  for (const std::string& step : setup.scaling_order) {
    if (step == "measurements") {
      for (std::size_t k = 0; k < setup.measurements.size(); ++k)
        for (const std::string& body : setup.measurements[k].bodies) {
          const int j = body_of(body);
          if (j < 0) continue;
          out.segment_scale[j] = out.measurements[k].factor;
          out.source[j] = "measurement " + setup.measurements[k].name;
        }
    } else {
      for (const OsimManualScale& s : setup.manual_scales) {
        const int j = body_of(s.body);
        if (j < 0) continue;
        out.segment_scale[j] = s.factor;
        out.source[j] = "manual";
      }
    }
  }
  return out;
}

}  // namespace mocap
