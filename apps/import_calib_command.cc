// mocap import-calib FILE --out rig.json [--up y|z] [--units m|mm] [--qualisys-distortion ...]: a camera
// calibration from another tool into our rig.json, by the input's extension:
//   .qca.txt (or .qca)  Qualisys QTM calibration export (calib/qualisys_import.h);
//   .toml               anipose / Pose2Sim / caliscope TOML (calib/toml_calibration.h).
// --up: the file world's up axis (neither format records it). Default y keeps the axes; z turns a Z-up
//       world (QTM's and Pose2Sim's usual one) to our Y up, as `mocap convert --up z` does for markers.
// --units: the unit of a TOML's translations (default m; anipose writes its board's unit, often mm).
// --qualisys-distortion: as-written (default), divided-by-64 (Pose2Sim's conversion) or none.
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "calib/qualisys_import.h"
#include "calib/toml_calibration.h"
#include "core/error.h"
#include "core/io/rig_json.h"

namespace mocap::apps {

namespace {

struct ImportCalibOptions {
  std::string input, output, up = "y", units = "m", qualisys_distortion = "as-written";
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int ImportCalib(const ImportCalibOptions& o) {
  std::string name = std::filesystem::path(o.input).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const UpAxis up = *UpAxisFromName(o.up);
  CameraRig rig;
  if (EndsWith(name, ".qca.txt") || EndsWith(name, ".qca")) {
    if (o.units != "m") throw UsageError("--units applies to a .toml input only (QTM writes millimetres)");
    QualisysImportOptions options{.up_axis = up};
    if (o.qualisys_distortion == "divided-by-64") options.distortion = QualisysDistortion::kDividedBy64;
    if (o.qualisys_distortion == "none") options.distortion = QualisysDistortion::kNone;
    rig = ReadQualisysCalibration(o.input, options);
  } else if (EndsWith(name, ".toml")) {
    if (o.qualisys_distortion != "as-written") {
      throw UsageError("--qualisys-distortion applies to a .qca.txt input only");
    }
    rig = ReadTomlCalibration(
        o.input,
        {.up_axis = up, .length_unit = o.units == "mm" ? LengthUnit::kMillimetre : LengthUnit::kMetre});
  } else {
    throw UsageError("unknown calibration type of '" + o.input + "' (expected .qca.txt, .qca or .toml)");
  }
  WriteRigJson(o.output, rig);
  std::cout << "wrote " << o.output << ": " << rig.NumCameras() << " cameras; world "
            << (up == UpAxis::kZ ? "turned from Z up to Y up" : "axes kept as in the file (taken as Y up)")
            << "\n";
  return kExitSuccess;
}

}  // namespace

Command ImportCalibCommand() {
  return {"import-calib",
          "Import a camera calibration (Qualisys .qca.txt, anipose/Pose2Sim TOML) to rig.json",
          [](CLI::App& app) {
            auto o = std::make_shared<ImportCalibOptions>();
            app.add_option("FILE", o->input, "Calibration file (.qca.txt, .qca, .toml)")->required();
            app.add_option("--out", o->output, "Output rig.json")->required();
            app.add_option("--up", o->up, "Up axis of the file's world; z turns it to Y up")
                ->check(CLI::IsMember({"y", "z"}))
                ->capture_default_str();
            app.add_option("--units", o->units, "Unit of a TOML's translations")
                ->check(CLI::IsMember({"m", "mm"}))
                ->capture_default_str();
            app.add_option("--qualisys-distortion", o->qualisys_distortion,
                           "QTM distortion coefficients: as-written, divided-by-64 (as Pose2Sim) or none")
                ->check(CLI::IsMember({"as-written", "divided-by-64", "none"}))
                ->capture_default_str();
            return [o]() { return ImportCalib(*o); };
          }};
}

}  // namespace mocap::apps
