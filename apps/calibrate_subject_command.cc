// mocap calibrate-subject --model TEMPLATE --static FILE [--rom FILE] [--scale-setup Setup_Scale.xml]
// [--plugin-gait] [--rate HZ] --out OUT: the subject's model from a template and a static trial (and a
// range-of-motion take), ik/subject_calibration.h. With an OpenSim Scale setup, the segment scales are
// OpenSim's measured and manual ones (ik/measured_scaling.h) and are held; report.json then lists each
// measurement. With --plugin-gait (a model with Plug-in Gait's joints, a C3D static with Vicon's PROCESSING
// measurements), the joint centres are also fitted to Plug-in Gait's (ik/plugin_gait_joint_centres.h);
// report.json lists them as markers. Marker files: C3D, TRC or markers.csv (with --rate). Writes
// OUT/subject.json (mocap-model/1) and OUT/report.json:
// scale_factors by segment, per marker its static RMS and how far it moved, per joint how far its centre
// moved, the marker fit of each take, the time. Exit 1 when the subject moves in the static trial (naming
// the markers) or the solve fails.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/marker_file.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/model_json.h"
#include "core/io/osim.h"
#include "core/io/summary_json.h"
#include "ik/measured_scaling.h"
#include "ik/plugin_gait_joint_centres.h"
#include "ik/subject_calibration.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct CalibrateSubjectOptions {
  std::string model, static_trial, rom, scale_setup, output;
  double rate_hz = 0;
  bool plugin_gait = false;
  SubjectCalibrationOptions options;
};

int CalibrateSubjectRun(const CalibrateSubjectOptions& o) {
  try {
    o.options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const KinematicModel model = ReadModelJson(o.model);
  if (o.plugin_gait && (!o.rom.empty() || LowerCaseExtension(o.static_trial) != ".c3d"))
    throw UsageError("--plugin-gait needs a C3D static trial (its PROCESSING group) and no --rom");
  C3dParameterTree static_parameters;
  const MarkerTrajectories standing = ReadMarkerFile(o.static_trial, o.rate_hz, &static_parameters);
  std::optional<MarkerTrajectories> rom;
  if (!o.rom.empty()) rom = ReadMarkerFile(o.rom, o.rate_hz);
  SubjectCalibrationOptions options = o.options;
  std::optional<MeasuredScaling> measured;
  if (!o.scale_setup.empty()) {
    measured =
        ScaleFromSetup(model, standing, ReadOsimScaleSetup(o.scale_setup), o.scale_setup, o.static_trial);
    options.segment_scale = measured->segment_scale;
  }
  const SubjectCalibration c =
      o.plugin_gait ? CalibratePluginGaitSubject(model, standing,
                                                 PluginGaitSubjectFromC3d(static_parameters, o.static_trial),
                                                 options, o.static_trial)
                    : CalibrateSubject(model, standing, rom ? &*rom : nullptr, options, o.static_trial);
  const SubjectCalibrationSummary& s = c.summary;
  std::cout << s.BriefReport();
  if (!s.IsUsable()) throw Error(o.static_trial, "", "subject calibration failed: " + s.message);
  nlohmann::json report = StageSummaryToJson(s);
  report["stage"] = "calibrate-subject";
  report["model"] = o.model;
  report["static"] = {{"file", o.static_trial}, {"frames", s.num_static_frames}, {"rms_m", s.static_rms_m}};
  if (rom) report["rom"] = {{"file", o.rom}, {"frames", s.num_rom_frames}, {"rms_m", s.rom_rms_m}};
  nlohmann::json scales = nlohmann::json::object(), joints = nlohmann::json::object();
  for (int j = 0; j < model.NumJoints(); ++j) {
    scales[model.joint(j).name] = s.segment_scale[j];
    joints[model.joint(j).name] = {{"centre_moved_m", s.joint_offset_moved_m[j]}};
  }
  report["scale_factors"] = scales;
  if (measured) {
    nlohmann::json m = nlohmann::json::array(), source = nlohmann::json::object();
    for (const MeasuredScaleFactor& f : measured->measurements)
      m.push_back({{"name", f.measurement},
                   {"factor", f.factor},
                   {"model_distance_m", f.model_distance_m},
                   {"static_distance_m", f.static_distance_m}});
    for (int j = 0; j < model.NumJoints(); ++j) source[model.joint(j).name] = measured->source[j];
    report["scale_setup"] = {{"file", o.scale_setup},
                             {"static_frames", measured->num_static_frames},
                             {"measurements", m},
                             {"scale_source", source},
                             {"skipped_bodies", measured->skipped_bodies}};
    for (const std::string& b : measured->skipped_bodies)
      std::cerr << "warning: " << o.scale_setup << ": body '" << b << "' is not in the model; not scaled\n";
  }
  report["joints"] = joints;
  nlohmann::json markers = nlohmann::json::array();
  for (const MarkerCalibrationFigures& m : s.markers)
    markers.push_back({{"name", m.name},
                       {"static_rms_m", m.rms_m},
                       {"offset_moved_m", m.offset_moved_m},
                       {"static_frames", m.frames}});
  report["markers"] = markers;
  report["ceres_iterations"] = s.ceres_iterations;
  report["time_s"] = {{"calibration", s.elapsed_s}};
  const fs::path out(o.output);
  fs::create_directories(out);
  WriteModelJson((out / "subject.json").string(), c.model);
  WriteJsonFile((out / "report.json").string(), report);
  std::cout << "wrote " << (out / "subject.json").string() << ", report.json\n";
  return kExitSuccess;
}

}  // namespace

Command CalibrateSubjectCommand() {
  return {
      "calibrate-subject", "A subject's model from a template and a static trial (segment scales, offsets)",
      [](CLI::App& app) {
        auto o = std::make_shared<CalibrateSubjectOptions>();
        app.add_option("--model", o->model, "Template model (mocap-model/1)")->required();
        app.add_option("--static", o->static_trial, "Static trial: .c3d, .trc or markers.csv")->required();
        app.add_option("--rom", o->rom, "Range-of-motion take (joint centres from functional motion)");
        app.add_option("--scale-setup", o->scale_setup,
                       "OpenSim Scale setup (Setup_Scale.xml): hold its measured and manual segment scales");
        app.add_flag("--plugin-gait", o->plugin_gait,
                     "Also fit the joint centres to Plug-in Gait's, from the C3D's PROCESSING measurements");
        app.add_option("--rate", o->rate_hz, "Frame rate of markers.csv inputs, Hz");
        app.add_option("--out", o->output, "Output folder")->required();
        app.add_option("--static-frames", o->options.static_frames, "Frames sampled from the static trial")
            ->capture_default_str();
        app.add_option("--rom-frames", o->options.rom_frames, "Frames sampled from the range of motion")
            ->capture_default_str();
        app.add_option("--marker-noise", o->options.marker_noise_m, "Marker noise, metres")
            ->capture_default_str();
        return [o]() { return CalibrateSubjectRun(*o); };
      }};
}

}  // namespace mocap::apps
