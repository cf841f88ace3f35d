#include "ik/plugin_gait_joint_centres.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/error.h"

namespace mocap {

namespace {

// The point at `offset` from `marker` in the plane of `proximal`, `wand` and `marker`, seen from which the
// proximal centre and the marker are at a right angle, on the side of the proximal-marker line away from the
// wand (Plug-in Gait's chord function).
std::optional<Eigen::Vector3d> Chord(const Eigen::Vector3d& proximal, const Eigen::Vector3d& wand,
                                     const Eigen::Vector3d& marker, double offset) {
  const Eigen::Vector3d along = proximal - marker;
  const double length = along.norm();
  if (!(length > offset)) return std::nullopt;
  const Eigen::Vector3d u = along / length;
  Eigen::Vector3d v = (wand - marker) - (wand - marker).dot(u) * u;
  if (!(v.norm() > 1e-9)) return std::nullopt;
  v.normalize();
  const double c = offset / length, s = std::sqrt(1 - c * c);
  return Eigen::Vector3d(marker + offset * (c * u - s * v));
}

}  // namespace

void PluginGaitSubject::Check() const {
  for (int side = 0; side < 2; ++side) {
    const char* name = side == 0 ? "left" : "right";
    if (!(leg_length_m[side] > 0) || !(knee_width_m[side] > 0) || !(ankle_width_m[side] > 0))
      throw std::invalid_argument(std::string("PluginGaitSubject: the ") + name +
                                  " leg length, knee and ankle widths must be positive");
    if (!(asis_trochanter_m[side] >= 0))
      throw std::invalid_argument("PluginGaitSubject.asis_trochanter_m must not be negative");
  }
  if (!(inter_asis_m >= 0) || !(marker_diameter_m > 0))
    throw std::invalid_argument(
        "PluginGaitSubject: inter_asis_m must not be negative, marker_diameter_m must be positive");
}

PluginGaitSubject PluginGaitSubjectFromC3d(const C3dParameterTree& parameters, const std::string& file) {
  const auto optional_mm = [&](const std::string& name) -> double {
    const std::optional<double> v = parameters.Number("PROCESSING", name);
    if (v && !std::isfinite(*v)) throw Error(file, "PROCESSING:" + name, "not a finite number");
    return v && *v > 0 ? *v * 1e-3 : 0.0;
  };
  const auto required_mm = [&](const std::string& name) {
    const double v = optional_mm(name);
    if (!(v > 0))
      throw Error(
          file, "PROCESSING:" + name,
          "missing or not positive: Plug-in Gait needs the subject's leg lengths, knee and ankle widths");
    return v;
  };
  PluginGaitSubject s;
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "L" : "R";
    s.leg_length_m[side] = required_mm(p + "LegLength");
    s.knee_width_m[side] = required_mm(p + "KneeWidth");
    s.ankle_width_m[side] = required_mm(p + "AnkleWidth");
    s.asis_trochanter_m[side] = optional_mm(p + "AsisTrocanterDistance");
    for (const char* angle : {"TibialTorsion", "ThighRotation", "ShankRotation"}) {
      const std::optional<double> v = parameters.Number("PROCESSING", p + angle);
      if (v && *v != 0)
        throw Error(file, "PROCESSING:" + p + angle, "a nonzero value is not modelled (only 0)");
    }
  }
  s.inter_asis_m = optional_mm("InterAsisDistance");
  if (const double d = optional_mm("MarkerDiameter"); d > 0) s.marker_diameter_m = d;
  return s;
}

MarkerTrajectories PluginGaitJointCentres(const MarkerTrajectories& markers, const PluginGaitSubject& subject,
                                          const std::string& source_name) {
  subject.Check();
  const auto index = [&](const std::string& name) {
    const auto m = markers.IndexOf(name);
    if (!m) throw Error(source_name, "", "no marker '" + name + "' (Plug-in Gait's joint centres need it)");
    return *m;
  };
  const bool psis = markers.IndexOf("LPSI") && markers.IndexOf("RPSI");
  const std::vector<int> pelvis =
      psis ? std::vector<int>{index("LASI"), index("RASI"), index("LPSI"), index("RPSI")}
           : std::vector<int>{index("LASI"), index("RASI"), index("SACR")};
  std::array<std::array<int, 4>, 2> leg;  // THI, KNE, TIB, ANK per side.
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "L" : "R";
    leg[side] = {index(p + "THI"), index(p + "KNE"), index(p + "TIB"), index(p + "ANK")};
  }
  MarkerTrajectories out({"LHJC", "RHJC", "LKJC", "RKJC", "LAJC", "RAJC"}, markers.NumFrames(),
                         markers.FrameRateHz());
  const double theta = 0.5, beta = 0.314, mm = 0.5 * subject.marker_diameter_m;
  for (int f = 0; f < markers.NumFrames(); ++f) {
    const auto at = [&](int m) -> std::optional<Eigen::Vector3d> {
      const auto& s = markers.At(f, m);
      return s ? std::optional(s->position_in_world) : std::nullopt;
    };
    bool complete = true;
    for (const int m : pelvis) complete = complete && at(m).has_value();
    if (!complete) continue;
    const Eigen::Vector3d lasi = *at(pelvis[0]), rasi = *at(pelvis[1]);
    const Eigen::Vector3d back =
        psis ? Eigen::Vector3d(0.5 * (*at(pelvis[2]) + *at(pelvis[3]))) : *at(pelvis[2]);
    const Eigen::Vector3d origin = 0.5 * (lasi + rasi);
    const Eigen::Vector3d y = (lasi - rasi).normalized();
    const Eigen::Vector3d z = (origin - back).cross(y).normalized();  // Up: forward x left.
    const Eigen::Vector3d x = y.cross(z);
    const double aa = 0.5 * (subject.inter_asis_m > 0 ? subject.inter_asis_m : (lasi - rasi).norm());
    for (int side = 0; side < 2; ++side) {
      const double leg_mm = subject.leg_length_m[side] * 1e3;
      const double c = (0.115 * leg_mm - 15.3) * 1e-3;
      const double trochanter = subject.asis_trochanter_m[side] > 0 ? subject.asis_trochanter_m[side]
                                                                    : (0.1288 * leg_mm - 48.56) * 1e-3;
      const double hx = c * std::cos(theta) * std::sin(beta) - (trochanter + mm) * std::cos(beta);
      const double hy = (side == 0 ? 1 : -1) * (aa - c * std::sin(theta));
      const double hz = -c * std::cos(theta) * std::cos(beta) - (trochanter + mm) * std::sin(beta);
      const Eigen::Vector3d hip = origin + hx * x + hy * y + hz * z;
      out.Set(f, side, {hip, {}, {}, false});
      const auto thi = at(leg[side][0]), kne = at(leg[side][1]), tib = at(leg[side][2]),
                 ank = at(leg[side][3]);
      if (!thi || !kne) continue;
      const auto knee =
          Chord(hip, *thi, *kne, 0.5 * (subject.knee_width_m[side] + subject.marker_diameter_m));
      if (!knee) continue;
      out.Set(f, 2 + side, {*knee, {}, {}, false});
      if (!tib || !ank) continue;
      const auto ankle =
          Chord(*knee, *tib, *ank, 0.5 * (subject.ankle_width_m[side] + subject.marker_diameter_m));
      if (ankle) out.Set(f, 4 + side, {*ankle, {}, {}, false});
    }
  }
  return out;
}

SubjectCalibration CalibratePluginGaitSubject(const KinematicModel& template_model,
                                              const MarkerTrajectories& static_trial,
                                              const PluginGaitSubject& subject,
                                              const SubjectCalibrationOptions& options,
                                              const std::string& static_name) {
  const MarkerTrajectories centres = PluginGaitJointCentres(static_trial, subject, static_name);
  const std::array<std::pair<const char*, const char*>, 6> joint_of = {{{"LHJC", "l_hip"},
                                                                        {"RHJC", "r_hip"},
                                                                        {"LKJC", "l_knee"},
                                                                        {"RKJC", "r_knee"},
                                                                        {"LAJC", "l_ankle"},
                                                                        {"RAJC", "r_ankle"}}};
  std::vector<Marker> markers = template_model.markers();
  for (const auto& [point, joint] : joint_of) {
    const auto j = template_model.JointIndex(joint);
    if (!j)
      throw Error(static_name, "", std::string("the model has no joint '") + joint + "' (Plug-in Gait's)");
    Marker m;
    m.name = point;
    m.segment = *j;
    m.placement_sd_m = Eigen::Vector3d::Constant(1e-6);
    markers.push_back(m);
  }
  // The static trial with the centres as markers.
  std::vector<std::string> names = static_trial.MarkerNames();
  for (const std::string& c : centres.MarkerNames()) names.push_back(c);
  MarkerTrajectories targets(names, static_trial.NumFrames(), static_trial.FrameRateHz());
  for (int f = 0; f < static_trial.NumFrames(); ++f) {
    for (int m = 0; m < static_trial.NumMarkers(); ++m)
      if (const auto& s = static_trial.At(f, m)) targets.Set(f, m, *s);
    for (int c = 0; c < centres.NumMarkers(); ++c)
      if (const auto& s = centres.At(f, c)) targets.Set(f, static_trial.NumMarkers() + c, *s);
  }
  SubjectCalibration out =
      CalibrateSubject(WithInputContext(static_name, "Plug-in Gait centres",
                                        [&] { return template_model.WithMarkers(markers); }),
                       targets, nullptr, options, static_name);
  std::vector<Marker> calibrated = out.model.markers();
  calibrated.resize(template_model.NumMarkers());
  out.model = out.model.WithMarkers(std::move(calibrated));
  return out;
}

}  // namespace mocap
