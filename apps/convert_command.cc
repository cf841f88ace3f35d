// mocap convert IN OUT [--up y|z] [--units m|mm] [--skeleton ASF] [--rate HZ]: file-format conversion by
// extension.
//
//   markers  IN .c3d | .trc | .csv (markers.csv)  ->  OUT .c3d | .trc | .csv
//   motion   IN .bvh | .amc (+ --skeleton, default the single .asf beside it) | .asf
//            ->  OUT .bvh, or the joint-motion CSV pair: OUT ending in angles.csv (root.csv is written
//                beside it) or OUT a folder (existing, or a path without extension), which gets angles.csv
//                and root.csv.
// --up z: the input is Z up; it is turned to the project's Y up ((x, y, z) -> (x, z, -y), a rotation about
//         x), the only axis change made. Default y: axes are kept.
// --units: length unit of a C3D or TRC output (default: the input's when it has one, else mm); of a BVH
//          output m or mm (default: CMU's unit, 0.056444 m, which `mocap` reads by default). CSV is always
//          metres.
// --rate: frame rate of a markers.csv input (which stores none); required when writing C3D or TRC from it.
// C3D -> C3D keeps every parameter of the input; residuals and camera masks survive C3D and CSV outputs (TRC
// has none).
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "core/error.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/file_util.h"
#include "core/io/markers_csv.h"
#include "core/io/motion_csv.h"
#include "core/io/motion_file.h"
#include "core/io/trc.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct ConvertOptions {
  std::string input, output, up = "y", units, skeleton;
  double rate_hz = 0;
};

// Z up -> Y up: a rotation of -90 degrees about x.
const Eigen::Quaterniond kYUpFromZUp(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));

int ConvertMarkers(const ConvertOptions& o, const std::string& in_ext, const std::string& out_ext) {
  MarkerTrajectories markers;
  std::optional<C3dFile> c3d;
  std::string input_units;
  if (in_ext == ".c3d") {
    c3d = ReadC3d(o.input);
    for (const std::string& w : c3d->warnings) std::cerr << o.input << ": warning: " << w << "\n";
    markers = c3d->points;
    input_units = c3d->point_units;
  } else if (in_ext == ".trc") {
    const TrcFile trc = ReadTrc(o.input);
    for (const std::string& w : trc.warnings) std::cerr << o.input << ": warning: " << w << "\n";
    markers = trc.markers;
    input_units = trc.units;
  } else {
    MOCAP_CHECK(out_ext == ".csv" || o.rate_hz > 0,
                "a markers.csv input stores no frame rate: give --rate HZ");
    markers = ReadMarkersCsv(o.input, o.rate_hz);
  }
  if (o.up == "z") {
    for (int f = 0; f < markers.NumFrames(); ++f) {
      for (int m = 0; m < markers.NumMarkers(); ++m) {
        if (auto& s = markers.At(f, m)) s->position_in_world = kYUpFromZUp * s->position_in_world;
      }
    }
  }
  std::string units = o.units;
  if (units.empty()) units = (input_units == "m" || input_units == "mm") ? input_units : "mm";
  if (out_ext == ".c3d") {
    C3dFile out = c3d ? *c3d : C3dFromMarkers(markers);
    out.points = markers;
    out.point_units = units;
    WriteC3d(o.output, out);
  } else if (out_ext == ".trc") {
    WriteTrc(o.output, markers, {.units = units});
  } else {
    WriteMarkersCsv(o.output, markers);
  }
  std::cout << "wrote " << o.output << ": " << markers.NumMarkers() << " markers, " << markers.NumFrames()
            << " frames at " << markers.FrameRateHz() << " Hz\n";
  return kExitSuccess;
}

int ConvertMotion(const ConvertOptions& o, const std::string& out_ext) {
  MotionFile file = ReadMotionFile(o.input, o.skeleton);
  if (o.up == "z") {
    for (int f = 0; f < file.motion.NumFrames(); ++f) {
      file.motion.RootPositionInWorld(f) = kYUpFromZUp * file.motion.RootPositionInWorld(f);
      file.motion.LocalRotation(f, 0) = (kYUpFromZUp * file.motion.LocalRotation(f, 0)).normalized();
    }
  }
  if (out_ext == ".bvh") {
    BvhWriteOptions options;
    if (o.units == "m") options.length_to_m = 1;
    if (o.units == "mm") options.length_to_m = 1e-3;
    WriteBvh(o.output, file.model, file.motion, options);
    std::cout << "wrote " << o.output << ": " << file.model.NumJoints() << " joints, "
              << file.motion.NumFrames() << " frames at " << file.motion.FrameRateHz() << " Hz\n";
    return kExitSuccess;
  }
  fs::path angles = o.output, root;
  if (fs::path(o.output).filename() == "angles.csv") {
    root = fs::path(o.output).parent_path() / "root.csv";
  } else {
    MOCAP_CHECK(out_ext.empty() || fs::is_directory(o.output),
                "joint-motion CSV output must be a folder or a path ending in angles.csv, got " << o.output);
    angles = fs::path(o.output) / "angles.csv";
    root = fs::path(o.output) / "root.csv";
  }
  WriteMotionCsv(angles.string(), root.string(), file.motion);
  std::cout << "wrote " << angles.string() << " and " << root.string() << ": " << file.model.NumJoints()
            << " joints, " << file.motion.NumFrames() << " frames\n";
  return kExitSuccess;
}

int Convert(const ConvertOptions& o) {
  const std::string in_ext = LowerCaseExtension(o.input), out_ext = LowerCaseExtension(o.output);
  const bool markers_in = in_ext == ".c3d" || in_ext == ".trc" || in_ext == ".csv";
  const bool motion_in = in_ext == ".bvh" || in_ext == ".amc" || in_ext == ".asf";
  MOCAP_CHECK(markers_in || motion_in,
              "unknown input type '" << in_ext << "' (expected .c3d .trc .csv .bvh .amc .asf)");
  MOCAP_CHECK(o.units.empty() || o.units == "m" || o.units == "mm", "--units must be m or mm");
  MOCAP_CHECK(fs::absolute(o.input) != fs::absolute(o.output), "OUT must differ from IN");
  if (markers_in) {
    MOCAP_CHECK(out_ext == ".c3d" || out_ext == ".trc" || out_ext == ".csv",
                "markers convert to .c3d, .trc or .csv, not '" << out_ext << "'");
    return ConvertMarkers(o, in_ext, out_ext);
  }
  MOCAP_CHECK(out_ext == ".bvh" || out_ext == ".csv" || out_ext.empty() || fs::is_directory(o.output),
              "skeleton motion converts to .bvh or to angles.csv + root.csv, not '" << o.output << "'");
  return ConvertMotion(o, out_ext);
}

}  // namespace

Command ConvertCommand() {
  return {"convert", "Convert markers (C3D, TRC, CSV) and skeleton motion (BVH, ASF/AMC -> BVH or CSV)",
          [](CLI::App& app) {
            auto o = std::make_shared<ConvertOptions>();
            app.add_option("IN", o->input, "Input file (.c3d .trc .csv .bvh .amc .asf)")->required();
            app.add_option("OUT", o->output,
                           "Output file (.c3d .trc .csv .bvh), or a folder / angles.csv for motion")
                ->required();
            app.add_option("--up", o->up, "Up axis of the input; z turns it to Y up")
                ->check(CLI::IsMember({"y", "z"}))
                ->capture_default_str();
            app.add_option(
                   "--units", o->units,
                   "Length unit of a C3D/TRC/BVH output: m or mm (default: the input's; BVH: CMU unit)")
                ->check(CLI::IsMember({"m", "mm"}));
            app.add_option("--skeleton", o->skeleton,
                           "ASF skeleton of an .amc input (default: the single .asf beside it)");
            app.add_option("--rate", o->rate_hz, "Frame rate (Hz) of a markers.csv input");
            return [o]() { return Convert(*o); };
          }};
}

}  // namespace mocap::apps
