// mocap calibrate --wand TAKE [--wand-geometry 0,0.2,0.5] [--lframe TAKE] [--intrinsics rig.json]
//                 [--image-size WxH] --out DIR: every camera of a rig from a wand wave, in the world an
//                 L-frame defines (calib/wand_calibration.h, calib/world_frame.h). Writes DIR/rig.json and
//                 DIR/report.json; exit 1 when the calibration is not usable.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "calib/wand_calibration.h"
#include "calib/world_frame.h"
#include "core/error.h"
#include "core/io/json_util.h"
#include "core/io/rig_json.h"
#include "core/io/summary_json.h"
#include "core/io/take_io.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CalibrateArgs {
  std::string wand, lframe, intrinsics, image_size, wand_geometry = "0,0.2,0.5", out;
  double fov_deg = 60;
  bool refine_k3 = false;
  int threads = 1;
};

std::vector<double> ParseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    try {
      values.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (used != item.size()) throw std::invalid_argument(option + ": '" + item + "' is not a number");
  }
  return values;
}

// The cameras to calibrate: their names from the take, sizes and initial intrinsics from --intrinsics, or
// nominal from --image-size.
CameraRig InitialRig(const CalibrateArgs& args, const Take& take) {
  CameraRig rig;
  if (!args.intrinsics.empty()) {
    const CameraRig given = ReadRigJson(args.intrinsics);
    for (const std::string& name : take.cameras) {
      const auto k = given.IndexOf(name);
      if (!k) throw Error(args.intrinsics, "cameras", "no camera '" + name + "' (the wand take has it)");
      rig.cameras.push_back(given.cameras[*k]);
    }
    return rig;
  }
  int width = 0, height = 0;
  char x = 0;
  std::istringstream size(args.image_size);
  if (!(size >> width >> x >> height) || x != 'x' || width < 16 || height < 16 || !size.eof()) {
    throw std::invalid_argument("--image-size: expected WxH such as 1920x1080, got '" + args.image_size +
                                "'");
  }
  for (const std::string& name : take.cameras)
    rig.cameras.push_back(NominalCamera(name, width, height, args.fov_deg));
  return rig;
}

json CalibrationReport(const WandCalibrationSummary& s) {
  json report = StageSummaryToJson(s);
  report["command"] = "calibrate";
  report["num_frames"] = s.num_frames;
  report["num_wand_frames"] = s.num_wand_frames;
  report["rms_reprojection_px"] = s.rms_reprojection_px;
  report["residual_sigma_px"] = s.residual_sigma_px;
  report["num_observations"] = s.num_observations;
  report["num_parameters"] = s.num_parameters;
  report["wand_length_mean_m"] = s.wand_length_mean_m;
  report["wand_length_sd_m"] = s.wand_length_sd_m;
  report["num_rounds"] = s.num_rounds;
  report["num_iterations"] = s.num_iterations;
  report["timings_s"] = {{"detection", s.detection_seconds},
                         {"initialisation", s.initialisation_seconds},
                         {"rounds", s.round_seconds}};
  json cameras = json::array();
  for (const CameraCalibrationFigures& c : s.cameras) {
    cameras.push_back({{"name", c.name},
                       {"num_points", c.num_points},
                       {"num_outliers", c.num_outliers},
                       {"rms_reprojection_px", c.rms_reprojection_px},
                       {"coverage", c.coverage},
                       {"wand_found", c.wand_found},
                       {"wand_not_found", c.wand_not_found},
                       {"wand_ambiguous", c.wand_ambiguous}});
  }
  report["cameras"] = cameras;
  return report;
}

int RunCalibrate(const CalibrateArgs& args) {
  if (args.intrinsics.empty() == args.image_size.empty())
    throw std::invalid_argument("give exactly one of --intrinsics rig.json and --image-size WxH");
  WandCalibrationOptions options;
  options.wand.marker_positions_m = ParseNumbers("--wand-geometry", args.wand_geometry);
  options.nominal_horizontal_fov_deg = args.fov_deg;
  options.intrinsics_given = !args.intrinsics.empty();
  options.refine_k3 = args.refine_k3;
  options.num_threads = args.threads;
  options.Check();
  const Take wand = ReadTake(args.wand);
  const WandCalibration calibration = CalibrateWithWand(wand, InitialRig(args, wand), options);
  json report = CalibrationReport(calibration.summary);
  CameraRig rig = calibration.rig;
  bool usable = calibration.summary.IsUsable();
  std::string world = "the first camera's frame (no --lframe)";
  if (usable && !args.lframe.empty()) {
    const WorldFrame frame = WorldFrameFromLFrame(rig, ReadTake(args.lframe), WorldFrameOptions{});
    report["world_frame"] = StageSummaryToJson(frame.summary);
    report["world_frame"]["fit_rms_m"] = frame.summary.fit_rms_m;
    report["world_frame"]["fit_max_m"] = frame.summary.fit_max_m;
    report["world_frame"]["num_clusters"] = frame.summary.num_clusters;
    if (frame.summary.IsUsable()) {
      rig = TransformRig(rig, frame.world_from_rig);
      world = "the L-frame's";
    } else {
      usable = false;
      world = "none: " + frame.summary.message;
    }
  }
  report["world"] = world;
  fs::create_directories(args.out);
  if (usable) WriteRigJson((fs::path(args.out) / "rig.json").string(), rig);
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << calibration.summary.BriefReport() << "  world frame: " << world << "\n";
  if (!usable) {
    std::cerr << "mocap calibrate: no usable calibration (" << args.wand
              << "): " << (calibration.summary.IsUsable() ? world : calibration.summary.message) << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command CalibrateCommand() {
  return {
      "calibrate",
      "Calibrate a rig from a wand wave (and an L-frame for the world frame): rig.json, report.json",
      [](CLI::App& app) {
        auto args = std::make_shared<CalibrateArgs>();
        app.add_option("--wand", args->wand, "Take folder of the wand wave (obs.csv + take.json)")
            ->required();
        app.add_option("--lframe", args->lframe, "Take folder of the L-frame on the floor (sets the world)");
        app.add_option("--wand-geometry", args->wand_geometry,
                       "Marker positions along the wand, metres, from its first marker")
            ->capture_default_str();
        app.add_option("--intrinsics", args->intrinsics, "rig.json with initial intrinsics and image sizes");
        app.add_option("--image-size", args->image_size,
                       "Image size of every camera, WxH (nominal intrinsics)");
        app.add_option("--fov-deg", args->fov_deg, "Nominal horizontal field of view without --intrinsics")
            ->capture_default_str();
        app.add_flag("--refine-k3", args->refine_k3,
                     "Also estimate k3 (fixed at its initial value otherwise)");
        app.add_option("--threads", args->threads, "Ceres threads")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_option("--out", args->out, "Output folder")->required();
        return [args]() { return RunCalibrate(*args); };
      }};
}

}  // namespace mocap::apps
