// mocap calibrate --wand TAKE [--wand-geometry 0,0.2,0.5] [--lframe TAKE] [--intrinsics rig.json]
//                 [--image-size WxH] --out DIR: every camera of a rig from a wand wave, in the world an
//                 L-frame defines (calib/wand_calibration.h, calib/world_frame.h). Without --intrinsics and
//                 --image-size, nominal intrinsics from the image sizes the wand take.json records.
// mocap calibrate --targets OBS.csv --object POINTS.csv (--image-size WxH | --intrinsics rig.json) --out DIR:
//                 from views of a target with identified points (calib/target_calibration.h).
// mocap calibrate --chessboard 9x6 --square 0.025 --images 'cam1/*.png' ['cam2/*.png' ...] --out DIR: the
//                 same from chessboard images, one glob per camera, images of one index simultaneous
//                 (calib/chessboard_detection.h); the detected corners go to DIR/observations.csv.
// mocap calibrate --charuco 5x7 --square 0.04 --marker 0.03 [--dictionary DICT_4X4_50] --images ... --out DIR:
//                 the same from ChArUco board images (calib/charuco_detection.h).
// Targets and boards calibrate in the first camera's frame, or with --floor-frame F in the world of the
// target lying flat on the floor in frame F (calib/target_world_frame.h).
// Each writes DIR/report.json, and DIR/rig.json and the figures of apps/calibration_figures.h (unless
// --no-figures) when usable; exit 1 without rig.json when the calibration is not usable (for a wand, also when
// its last adjustment round stopped on --max-iterations).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <glob.h>

#include "apps/calibration_figures.h"
#include "apps/command.h"
#include "calib/charuco_detection.h"
#include "calib/chessboard_detection.h"
#include "calib/target_calibration.h"
#include "calib/target_world_frame.h"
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
  std::string targets, object, chessboard, charuco, dictionary = CharucoPattern{}.dictionary, camera_names;
  std::vector<std::string> images;
  double square_m = 0, marker_m = 0;
  double fov_deg = 60;
  bool refine_k3 = false, fix_aspect_ratio = false, fix_k3 = false, no_figures = false;
  std::vector<std::string> fix, share;  // Wand: intrinsics groups.
  int threads = 1;
  int max_iterations = WandCalibrationOptions{}.max_iterations;
  int floor_frame = -1;  // Targets: the frame whose target pose sets the world (calib/target_world_frame.h).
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
// "WxH" (--image-size, --chessboard, --charuco): two integers of at least `min`.
std::pair<int, int> ParseSize(const std::string& option, const std::string& text, int min,
                              const std::string& example) {
  int width = 0, height = 0;
  char x = 0;
  std::istringstream size(text);
  if (!(size >> width >> x >> height) || x != 'x' || width < min || height < min || !size.eof())
    throw std::invalid_argument(option + ": expected WxH such as " + example + ", got '" + text + "'");
  return {width, height};
}

CameraRig InitialRig(const CalibrateArgs& args, const std::vector<std::string>& cameras,
                     const std::string& what, const Take* take = nullptr) {
  CameraRig rig;
  if (!args.intrinsics.empty()) {
    const CameraRig given = ReadRigJson(args.intrinsics);
    for (const std::string& name : cameras) {
      const auto k = given.IndexOf(name);
      if (!k) throw Error(args.intrinsics, "cameras", "no camera '" + name + "' (" + what + " has it)");
      rig.cameras.push_back(given.cameras[*k]);
    }
    return rig;
  }
  if (args.image_size.empty() && take) {  // Nominal intrinsics from the sizes take.json records.
    for (int k = 0; k < static_cast<int>(cameras.size()); ++k) {
      const std::optional<ImageSize> size = take->ImageSizeOf(k);
      if (!size)
        throw std::invalid_argument("give --image-size WxH or --intrinsics rig.json: " + what +
                                    "'s take.json has no image size for camera '" + cameras[k] + "'");
      rig.cameras.push_back(NominalCamera(cameras[k], size->width_px, size->height_px, args.fov_deg));
    }
    return rig;
  }
  const auto [width, height] = ParseSize("--image-size", args.image_size, 16, "1920x1080");
  for (const std::string& name : cameras)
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
                         {"rounds", s.round_seconds},
                         {"covariance", s.covariance_seconds}};
  // The cameras' centre and orientation SDs are of the rig's shape (calib/rig_shape_covariance.h).
  report["uncertainty_gauge"] = "rig_shape";
  report["largest_centre_error_median_m"] = s.largest_centre_error_median_m;
  report["largest_centre_error_p95_m"] = s.largest_centre_error_p95_m;
  json cameras = json::array();
  for (const CameraCalibrationFigures& c : s.cameras) {
    cameras.push_back({{"name", c.name},
                       {"num_points", c.num_points},
                       {"num_outliers", c.num_outliers},
                       {"rms_reprojection_px", c.rms_reprojection_px},
                       {"coverage", c.coverage},
                       {"wand_found", c.wand_found},
                       {"wand_not_found", c.wand_not_found},
                       {"wand_ambiguous", c.wand_ambiguous},
                       {"focal_sd_rel", c.focal_sd_rel},
                       {"centre_sd_m", c.centre_sd_m},
                       {"rotation_sd_deg", c.rotation_sd_deg}});
  }
  report["cameras"] = cameras;
  return report;
}

json TargetCalibrationReport(const TargetCalibrationSummary& s) {
  json report = StageSummaryToJson(s);
  report["command"] = "calibrate";
  report["num_frames"] = s.num_frames;
  report["num_views"] = s.num_views;
  report["num_shared_frames"] = s.num_shared_frames;
  report["rms_reprojection_px"] = s.rms_reprojection_px;
  report["residual_sigma_px"] = s.residual_sigma_px;
  report["num_observations"] = s.num_observations;
  report["num_parameters"] = s.num_parameters;
  report["num_iterations"] = s.num_iterations;
  report["timings_s"] = {{"initialisation", s.initialisation_seconds}, {"adjustment", s.adjustment_seconds}};
  json cameras = json::array();
  for (const TargetCameraFigures& c : s.cameras) {
    cameras.push_back({{"name", c.name},
                       {"num_views", c.num_views},
                       {"num_points", c.num_points},
                       {"num_outliers", c.num_outliers},
                       {"rms_reprojection_px", c.rms_reprojection_px},
                       {"coverage", c.coverage},
                       {"intrinsics_from_views", c.intrinsics_from_views},
                       {"initial_rms_px", c.initial_rms_px}});
  }
  report["cameras"] = cameras;
  return report;
}

// Each camera's name and RMS from a summary's per-camera figures, with its residuals for the histograms.
template <class Figures>
std::vector<CameraResiduals> ResidualsPerCamera(const std::vector<Figures>& cameras,
                                                const std::vector<std::vector<float>>& residuals_px) {
  std::vector<CameraResiduals> out;
  for (std::size_t k = 0; k < cameras.size(); ++k)
    out.push_back({cameras[k].name, cameras[k].rms_reprojection_px,
                   k < residuals_px.size() ? residuals_px[k] : std::vector<float>{}});
  return out;
}

// The sorted files of one shell pattern; a pattern matching nothing is a usage error.
std::vector<std::string> Glob(const std::string& pattern) {
  glob_t matches{};
  const int status = glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> paths(matches.gl_pathv, matches.gl_pathv + (status == 0 ? matches.gl_pathc : 0));
  globfree(&matches);
  if (paths.empty()) throw std::invalid_argument("--images: no file matches '" + pattern + "'");
  return paths;
}

int RunTargetCalibration(const CalibrateArgs& args) {
  const bool chessboard = !args.chessboard.empty(), charuco = !args.charuco.empty();
  const bool from_images = chessboard || charuco;
  const std::string board_option = chessboard ? "--chessboard" : "--charuco";
  TargetCalibrationOptions options;
  options.intrinsics_given = !args.intrinsics.empty();
  options.fix_aspect_ratio = args.fix_aspect_ratio;
  options.fix_k3 = args.fix_k3;
  options.num_threads = args.threads;
  options.Check();
  TargetObservations observations;
  CalibrationTarget target;
  CameraRig initial;
  json detection;
  std::string source;
  if (from_images) {
    if (!(args.square_m > 0))
      throw std::invalid_argument("--square: give the square size in metres, e.g. 0.025");
    if (args.images.empty()) throw std::invalid_argument("--images: give one glob per camera");
    if (!args.image_size.empty())
      throw std::invalid_argument("--image-size: not used with " + board_option +
                                  " (the images give the size)");
    std::vector<std::string> names;
    if (!args.camera_names.empty()) {
      std::stringstream list(args.camera_names);
      for (std::string name; std::getline(list, name, ',');) names.push_back(name);
      if (names.size() != args.images.size())
        throw std::invalid_argument("--cameras: " + std::to_string(names.size()) + " names for " +
                                    std::to_string(args.images.size()) + " --images globs");
    } else {
      for (std::size_t k = 0; k < args.images.size(); ++k) names.push_back("cam" + std::to_string(k + 1));
    }
    std::vector<CameraImages> cameras;
    for (std::size_t k = 0; k < args.images.size(); ++k) cameras.push_back({names[k], Glob(args.images[k])});
    const auto detection_start = std::chrono::steady_clock::now();
    TargetImageDetections d;
    if (chessboard) {
      const auto [columns, rows] = ParseSize("--chessboard", args.chessboard, 2, "9x6 (inner corners)");
      const ChessboardPattern pattern{columns, rows, args.square_m};
      d = DetectChessboards(cameras, pattern, ChessboardDetectionOptions{});
      target = pattern.Target();
    } else {
      const auto [squares_x, squares_y] = ParseSize("--charuco", args.charuco, 2, "5x7 (squares)");
      if (!(args.marker_m > 0 && args.marker_m < args.square_m))
        throw std::invalid_argument(
            "--marker: give the marker size in metres, under the square's (--square)");
      const CharucoPattern pattern{squares_x, squares_y, args.square_m, args.marker_m, args.dictionary};
      pattern.Check();
      d = DetectCharucoBoards(cameras, pattern, CharucoDetectionOptions{});
      target = pattern.Target();
    }
    const double detection_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - detection_start).count();
    observations = d.observations;
    if (!args.intrinsics.empty()) {
      initial = InitialRig(args, names, "--cameras");
    } else {
      for (std::size_t k = 0; k < names.size(); ++k)
        initial.cameras.push_back(
            NominalCamera(names[k], d.image_size_px[k].x(), d.image_size_px[k].y(), args.fov_deg));
    }
    detection = {{"found", d.found},
                 {"not_found", d.not_found},
                 {"images_not_found", d.images_not_found},
                 {"seconds", detection_s}};
    source = args.images.front();
  } else {
    if (args.object.empty()) throw std::invalid_argument("--targets needs --object POINTS.csv");
    if (args.intrinsics.empty() == args.image_size.empty())
      throw std::invalid_argument("give exactly one of --intrinsics rig.json and --image-size WxH");
    observations = ReadTargetObservationsCsv(args.targets);
    target = ReadCalibrationTargetCsv(args.object);
    initial = InitialRig(args, observations.cameras, args.targets);
    source = args.targets;
  }
  if (args.floor_frame >= 0 &&
      std::none_of(observations.observations.begin(), observations.observations.end(),
                   [&](const TargetObservation& o) { return o.frame == args.floor_frame; }))
    throw std::invalid_argument("--floor-frame " + std::to_string(args.floor_frame) + ": no observation of " +
                                source + " is of this frame");
  const TargetCalibration calibration = CalibrateWithTarget(observations, target, initial, options);
  json report = TargetCalibrationReport(calibration.summary);
  if (from_images) report["detection"] = detection;
  report["world"] = "the first camera's frame (no --floor-frame)";
  CameraRig rig = calibration.rig;
  Rigid3d world_from_rig;
  bool usable = calibration.summary.IsUsable();
  std::string failure = calibration.summary.message;
  if (usable && args.floor_frame >= 0) {
    const auto pose = calibration.world_from_target.find(args.floor_frame);
    if (pose == calibration.world_from_target.end()) {
      usable = false;
      failure = "--floor-frame " + std::to_string(args.floor_frame) +
                ": no camera has a usable view of the target in this frame";
      report["world"] = "none: " + failure;
    } else {
      const TargetWorldFrame frame = WorldFrameFromTargetOnFloor(rig, pose->second);
      world_from_rig = frame.world_from_rig;
      rig = TransformRig(rig, world_from_rig);
      report["world"] = "the target's on the floor at frame " + std::to_string(args.floor_frame);
      report["world_frame"] = {{"floor_frame", args.floor_frame}, {"warnings", frame.warnings}};
      for (const std::string& w : frame.warnings) std::cerr << "mocap calibrate: warning: " << w << "\n";
    }
  } else if (args.floor_frame >= 0) {
    report["world"] = "none: no usable calibration";
  }
  fs::create_directories(args.out);
  if (from_images)
    WriteTargetObservationsCsv((fs::path(args.out) / "observations.csv").string(), observations);
  if (usable) {
    WriteRigJson((fs::path(args.out) / "rig.json").string(), rig);
    if (!args.no_figures) {
      std::vector<Eigen::Vector3d> points;
      for (const auto& [frame, rig_from_target] : calibration.world_from_target)
        for (const auto& [id, point_in_target] : target.points_in_target)
          points.push_back(world_from_rig * (rig_from_target * point_in_target));
      report["figures"] =
          WriteCalibrationFigures(args.out, rig, points, "target points",
                                  ResidualsPerCamera(calibration.summary.cameras, calibration.residuals_px));
    }
  }
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << calibration.summary.BriefReport();
  if (!usable) {
    std::cerr << "mocap calibrate: no usable calibration (" << source << "): " << failure << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

int RunCalibrate(const CalibrateArgs& args) {
  const int modes =
      !args.wand.empty() + !args.targets.empty() + !args.chessboard.empty() + !args.charuco.empty();
  if (modes != 1)
    throw std::invalid_argument("give exactly one of --wand, --targets, --chessboard and --charuco");
  if (args.charuco.empty() && (args.marker_m != 0 || args.dictionary != CharucoPattern{}.dictionary))
    throw std::invalid_argument("--marker and --dictionary: only with --charuco");
  if (args.wand.empty()) {
    if (!args.lframe.empty())
      throw std::invalid_argument("--lframe: only with --wand (a target sets the world with --floor-frame)");
    return RunTargetCalibration(args);
  }
  if (args.floor_frame >= 0)
    throw std::invalid_argument(
        "--floor-frame: only with --targets, --chessboard or --charuco (a wand's world: --lframe)");
  if (!args.intrinsics.empty() && !args.image_size.empty())
    throw std::invalid_argument("give at most one of --intrinsics rig.json and --image-size WxH");
  WandCalibrationOptions options;
  options.wand.marker_positions_m = ParseNumbers("--wand-geometry", args.wand_geometry);
  options.nominal_horizontal_fov_deg = args.fov_deg;
  options.intrinsics_given = !args.intrinsics.empty();
  options.refine_k3 = args.refine_k3;
  for (const std::string& g : args.fix) {
    (g == "focal"             ? options.fix_focal
     : g == "principal-point" ? options.fix_principal_point
     : g == "radial"          ? options.fix_radial
                              : options.fix_tangential) = true;
  }
  for (const std::string& g : args.share) {
    (g == "focal"             ? options.share_focal
     : g == "principal-point" ? options.share_principal_point
                              : options.share_distortion) = true;
  }
  options.num_threads = args.threads;
  options.max_iterations = args.max_iterations;
  options.Check();
  const Take wand = ReadTake(args.wand);
  const WandCalibration calibration =
      CalibrateWithWand(wand, InitialRig(args, wand.cameras, "the wand take", &wand), options);
  json report = CalibrationReport(calibration.summary);
  CameraRig rig = calibration.rig;
  // A rig that stopped on the iteration limit is reported but not written: exit 1 means no rig.json.
  bool usable = calibration.summary.termination == Termination::kConverged;
  std::string world = "the first camera's frame (no --lframe)";
  Rigid3d world_from_rig;
  if (usable && !args.lframe.empty()) {
    const WorldFrame frame = WorldFrameFromLFrame(rig, ReadTake(args.lframe), WorldFrameOptions{});
    report["world_frame"] = StageSummaryToJson(frame.summary);
    report["world_frame"]["fit_rms_m"] = frame.summary.fit_rms_m;
    report["world_frame"]["fit_max_m"] = frame.summary.fit_max_m;
    report["world_frame"]["num_clusters"] = frame.summary.num_clusters;
    if (frame.summary.IsUsable()) {
      rig = TransformRig(rig, frame.world_from_rig);
      world_from_rig = frame.world_from_rig;
      world = "the L-frame's";
    } else {
      usable = false;
      world = "none: " + frame.summary.message;
    }
  }
  report["world"] = world;
  fs::create_directories(args.out);
  if (usable) WriteRigJson((fs::path(args.out) / "rig.json").string(), rig);
  if (usable && !args.no_figures) {
    std::vector<Eigen::Vector3d> sweep;
    for (const Eigen::Vector3d& p : calibration.wand_points_m) sweep.push_back(world_from_rig * p);
    report["figures"] =
        WriteCalibrationFigures(args.out, rig, sweep, "wand sweep",
                                ResidualsPerCamera(calibration.summary.cameras, calibration.residuals_px));
  }
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << calibration.summary.BriefReport() << "  world frame: " << world << "\n";
  if (!usable) {
    std::cerr << "mocap calibrate: no usable calibration (" << args.wand << "): "
              << (calibration.summary.termination == Termination::kConverged
                      ? world
                      : std::string(TerminationName(calibration.summary.termination)) + ": " +
                            calibration.summary.message)
              << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command CalibrateCommand() {
  return {
      "calibrate",
      "Calibrate a rig from a wand wave (and an L-frame for the world frame), from target observations or "
      "from chessboard or ChArUco images: rig.json, report.json",
      [](CLI::App& app) {
        auto args = std::make_shared<CalibrateArgs>();
        app.add_option("--wand", args->wand, "Take folder of the wand wave (obs.csv + take.json)");
        app.add_option("--targets", args->targets,
                       "Target observations CSV: frame,camera,point_id,x_px,y_px (with --object)");
        app.add_option("--object", args->object, "The target's points CSV: point_id,x_m,y_m,z_m");
        app.add_option("--chessboard", args->chessboard,
                       "Chessboard inner corners, COLUMNSxROWS such as 9x6");
        app.add_option("--charuco", args->charuco,
                       "ChArUco board squares, COLUMNSxROWS such as 5x7 (with --square, --marker, --images)");
        app.add_option("--marker", args->marker_m, "ChArUco marker size, metres");
        app.add_option("--dictionary", args->dictionary, "ChArUco markers' ArUco dictionary (OpenCV's name)")
            ->capture_default_str();
        app.add_option("--square", args->square_m, "Chessboard or ChArUco square size, metres");
        app.add_option("--images", args->images,
                       "With --chessboard or --charuco: one quoted glob per camera ('cam1/*.png'); sorted, "
                       "the same index "
                       "is the same instant");
        app.add_option("--cameras", args->camera_names,
                       "With --chessboard or --charuco: camera names, comma-separated "
                       "(default cam1, cam2, ...)");
        app.add_flag("--fix-aspect-ratio", args->fix_aspect_ratio,
                     "Targets and boards: hold fy / fx at its initial value (1 when nominal)");
        app.add_flag("--fix-k3", args->fix_k3, "Targets and boards: hold k3 at its initial value");
        app.add_option("--lframe", args->lframe, "Take folder of the L-frame on the floor (sets the world)");
        app.add_option("--floor-frame", args->floor_frame,
                       "Targets and boards: the frame (an image's index; --targets: the CSV's frame) in "
                       "which the target lies flat on the floor sets the world: origin at the target's "
                       "(0, 0, 0) (a chessboard's first inner corner, a ChArUco board's outer corner), x "
                       "along its x axis, y up")
            ->check(CLI::NonNegativeNumber);
        app.add_option("--wand-geometry", args->wand_geometry,
                       "Marker positions along the wand, metres, from its first marker")
            ->capture_default_str();
        app.add_option("--intrinsics", args->intrinsics, "rig.json with initial intrinsics and image sizes");
        app.add_option("--image-size", args->image_size,
                       "Image size of every camera, WxH (nominal intrinsics)");
        app.add_option("--fov-deg", args->fov_deg, "Nominal horizontal field of view without --intrinsics")
            ->capture_default_str();
        app.add_flag("--refine-k3", args->refine_k3,
                     "Wand: also estimate k3 (fixed at its initial value otherwise)");
        app.add_option("--fix", args->fix, "Wand: hold intrinsics groups at their initial values")
            ->delimiter(',')
            ->check(CLI::IsMember({"focal", "principal-point", "radial", "tangential"}));
        app.add_option("--share", args->share,
                       "Wand: one value of these groups for all cameras (identical cameras and lenses)")
            ->delimiter(',')
            ->check(CLI::IsMember({"focal", "principal-point", "distortion"}));
        app.add_option("--max-iterations", args->max_iterations,
                       "Wand: Ceres iterations per bundle-adjustment round; a final round that needs more "
                       "is no convergence (exit 1)")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_option("--threads", args->threads, "Ceres threads")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_flag("--no-figures", args->no_figures,
                     "Do not draw camera_layout.png and reprojection_histograms.png");
        app.add_option("--out", args->out, "Output folder")->required();
        return [args]() { return RunCalibrate(*args); };
      }};
}

}  // namespace mocap::apps
