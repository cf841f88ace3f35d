// mocap export-calib rig.json --format opencv|toml --out FILE [--up y|z] [--units m|mm]: our rig.json to
//   opencv  OpenCV YAML read by cv::FileStorage (calib/opencv_yaml_export.h);
//   toml    the TOML of anipose, Pose2Sim and caliscope (calib/toml_calibration.h).
// --up z: write the world Z up ((x, y, z) -> (x, -z, y), the inverse of `import-calib --up z`); default y.
// --units: the TOML's translation unit (default m).
#include <iostream>

#include "apps/command.h"
#include "calib/opencv_yaml_export.h"
#include "calib/toml_calibration.h"
#include "core/io/rig_json.h"

namespace mocap::apps {

namespace {

struct ExportCalibOptions {
  std::string input, output, format, up = "y", units = "m";
};

int ExportCalib(const ExportCalibOptions& o) {
  const UpAxis up = *UpAxisFromName(o.up);
  if (o.format == "opencv" && o.units != "m") throw UsageError("--units applies to --format toml only");
  const CameraRig rig = ReadRigJson(o.input);
  if (o.format == "opencv") {
    WriteOpenCvYaml(o.output, rig, {.up_axis = up});
  } else {
    WriteTomlCalibration(
        o.output, rig,
        {.up_axis = up, .length_unit = o.units == "mm" ? LengthUnit::kMillimetre : LengthUnit::kMetre});
  }
  std::cout << "wrote " << o.output << ": " << rig.NumCameras() << " cameras, " << o.format << ", "
            << UpAxisName(up) << " up\n";
  return kExitSuccess;
}

}  // namespace

Command ExportCalibCommand() {
  return {"export-calib", "Export rig.json to OpenCV YAML or anipose/Pose2Sim TOML", [](CLI::App& app) {
            auto o = std::make_shared<ExportCalibOptions>();
            app.add_option("RIG", o->input, "Input rig.json")->required();
            app.add_option("--format", o->format, "opencv (cv::FileStorage YAML) or toml (anipose/Pose2Sim)")
                ->required()
                ->check(CLI::IsMember({"opencv", "toml"}));
            app.add_option("--out", o->output, "Output file")->required();
            app.add_option("--up", o->up, "Up axis of the written world; z converts from our Y up")
                ->check(CLI::IsMember({"y", "z"}))
                ->capture_default_str();
            app.add_option("--units", o->units, "Unit of the TOML's translations")
                ->check(CLI::IsMember({"m", "mm"}))
                ->capture_default_str();
            return [o]() { return ExportCalib(*o); };
          }};
}

}  // namespace mocap::apps
