// mocap reconstruct --rig rig.json --obs TAKE --out OUT [options]: 3-D marker trajectories from a take.
//   Without --labelled: unlabelled blobs to unlabelled trajectories (reconstruct/reconstruction.h), one per
//     track, gaps inside a track filled by spline (reconstruct/gap_filling.h); labelling with a model is
//     not built yet. Exit 1 when no point was reconstructed.
//   --labelled: the take's observations carry labels and confidences (markerless keypoints, on-board
//     labelling): reconstruct/labelled_triangulation.h, with --min-weight, --max-reprojection-px,
//     --min-cameras and --no-undistort.
// Writes OUT/markers.csv, OUT/markers.c3d, OUT/markers.trc and OUT/report.json (the stage summary; per
// marker: coverage = the share of frames with a sample, mean residual in metres and mean reprojection
// error in pixels; the time).
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/io/c3d.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/rig_json.h"
#include "core/io/summary_json.h"
#include "core/io/take_io.h"
#include "core/io/trc.h"
#include "reconstruct/gap_filling.h"
#include "reconstruct/labelled_triangulation.h"
#include "reconstruct/reconstruction.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct ReconstructCommandOptions {
  std::string rig, obs, output;
  bool labelled = false;
  LabelledTriangulationOptions labelled_options;
  ReconstructionOptions options;  // Without --labelled.
  bool no_undistort = false;
};

void WriteMarkers(const fs::path& out, const MarkerTrajectories& markers) {
  WriteMarkersCsv((out / "markers.csv").string(), markers);
  WriteC3d((out / "markers.c3d").string(), C3dFromMarkers(markers));
  WriteTrc((out / "markers.trc").string(), markers);
}

// Per marker: frames with a sample, their share, and the mean residual (metres) where known.
nlohmann::json MarkersJson(const MarkerTrajectories& trajectories) {
  nlohmann::json markers = nlohmann::json::array();
  for (int m = 0; m < trajectories.NumMarkers(); ++m) {
    int present = 0, with_residual = 0;
    double sum_residual_m = 0;
    for (int f = 0; f < trajectories.NumFrames(); ++f) {
      const auto& s = trajectories.At(f, m);
      if (!s) continue;
      ++present;
      if (s->residual_m) sum_residual_m += *s->residual_m, ++with_residual;
    }
    nlohmann::json entry = {
        {"name", trajectories.MarkerNames()[m]},
        {"frames_present", present},
        {"coverage", trajectories.NumFrames() ? double(present) / trajectories.NumFrames() : 0.0}};
    if (with_residual) entry["mean_residual_m"] = sum_residual_m / with_residual;
    markers.push_back(entry);
  }
  return markers;
}

int ReconstructUnlabelled(const ReconstructCommandOptions& o, const CameraRig& rig, const Take& take) {
  // A camera the rig lacks is named with the file that lists it (ReconstructTake can only say "take").
  MapTakeOntoRig(take.cameras, rig, (fs::path(o.obs) / "take.json").string(), MissingRigCameras::kAllow);
  Reconstruction r = ReconstructTake(take, rig, o.options);
  // Gaps inside a track (a marker missed for up to --max-gap-frames) by spline; without labels there are
  // no segments for the rigid fill.
  GapFillingOptions fill;
  fill.max_spline_gap_frames = o.options.max_gap_frames;
  const GapFillingSummary filled = FillGaps(r.trajectories, fill);
  const ReconstructionSummary& s = r.summary;
  nlohmann::json report = StageSummaryToJson(s);
  report["stage"] = "reconstruct";
  report["mode"] = "unlabelled";
  report["num_frames"] = s.num_frames;
  report["num_tracks"] = s.num_tracks;
  report["num_points"] = s.num_points;
  report["num_tracked_points"] = s.num_tracked_points;
  report["num_near_parallel"] = s.num_near_parallel;
  report["num_blobs_not_undistorted"] = s.num_not_undistorted;
  report["mean_residual_m"] = s.mean_residual_m;
  report["mean_reprojection_px"] = s.mean_reprojection_px;
  report["mean_cameras_per_point"] = s.mean_cameras_per_point;
  // Per camera: blobs in a point's solve, flagged merged (in a solve or not), rejected (claimed by no point:
  // ghosts, reflections, markers too few cameras saw).
  nlohmann::json cameras = nlohmann::json::array();
  long long blobs = 0, rejected = 0;
  for (const ReconstructionCameraFigures& c : s.cameras) {
    cameras.push_back({{"name", c.name},
                       {"blobs", c.blobs},
                       {"used", c.used},
                       {"merged", c.merged},
                       {"rejected", c.rejected}});
    blobs += c.blobs, rejected += c.rejected;
  }
  report["cameras"] = cameras;
  report["blobs"] = {{"total", blobs},
                     {"rejected", rejected},
                     {"merged_left_out", s.num_merged_left_out},
                     {"merged_used", s.num_merged_used}};
  report["markers"] = MarkersJson(r.trajectories);
  report["gaps"] = {{"found", filled.total.gaps_found},
                    {"filled", filled.total.gaps_filled_spline},
                    {"samples_filled", filled.total.samples_filled_spline},
                    {"left_too_long", filled.total.gaps_left_too_long},
                    {"left_at_ends", filled.total.gaps_left_at_ends}};
  report["time_s"] = {{"tracked", s.tracked_seconds},
                      {"new_points", s.new_point_seconds},
                      {"reconstruction", s.elapsed_s},
                      {"gap_filling", filled.elapsed_s}};
  const fs::path out = o.output;
  fs::create_directories(out);
  if (s.IsUsable()) WriteMarkers(out, r.trajectories);
  WriteJsonFile((out / "report.json").string(), report);
  std::cout << s.BriefReport();
  if (!s.IsUsable()) {
    std::cerr << "mocap reconstruct: " << s.message << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

int ReconstructLabelled(const ReconstructCommandOptions& o, const CameraRig& rig, const Take& take) {
  LabelledTriangulationOptions options = o.labelled_options;
  options.undistort = !o.no_undistort;
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const LabelledTrajectories r = TriangulateLabelledTake(take, rig, options, o.obs);
  std::cout << r.summary.BriefReport() << "\n";
  if (!r.summary.IsUsable()) throw Error(o.obs, "", r.summary.message);

  const fs::path out(o.output);
  fs::create_directories(out);
  WriteMarkers(out, r.markers);
  nlohmann::json report = StageSummaryToJson(r.summary);
  report["stage"] = "reconstruct";
  report["mode"] = "labelled";
  report["num_frames"] = r.summary.num_frames;
  report["num_points"] = r.summary.num_points;
  report["num_gaps"] = r.summary.num_gaps;
  report["num_views_used"] = r.summary.num_views_used;
  report["num_views_below_min_weight"] = r.summary.num_views_too_weak;
  report["num_views_excluded_by_reprojection"] = r.summary.num_views_excluded;
  report["options"] = {{"min_weight", options.min_weight},
                       {"max_reprojection_px", options.max_reprojection_px},
                       {"min_num_cameras", options.min_num_cameras},
                       {"undistort", options.undistort}};
  nlohmann::json markers = MarkersJson(r.markers);
  const int num_markers = r.markers.NumMarkers();
  for (int m = 0; m < num_markers; ++m) {
    double sum_px = 0;
    for (int f = 0; f < r.markers.NumFrames(); ++f) {
      if (r.markers.At(f, m)) sum_px += r.mean_reprojection_px[static_cast<std::size_t>(f) * num_markers + m];
    }
    const int present = markers[m]["frames_present"];
    if (present) markers[m]["mean_reprojection_px"] = sum_px / present;
  }
  report["markers"] = markers;
  report["time_s"] = {{"triangulation", r.summary.elapsed_s}};
  WriteJsonFile((out / "report.json").string(), report);
  std::cout << "wrote " << (out / "markers.csv").string() << ", markers.c3d, markers.trc, report.json\n";
  return kExitSuccess;
}

int Reconstruct(const ReconstructCommandOptions& o) {
  const CameraRig rig = ReadRigJson(o.rig);
  const Take take = ReadTake(o.obs);
  if (o.labelled) return ReconstructLabelled(o, rig, take);
  try {
    o.options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return ReconstructUnlabelled(o, rig, take);
}

}  // namespace

Command ReconstructCommand() {
  return {"reconstruct", "3-D marker trajectories from a take's 2-D observations", [](CLI::App& app) {
            auto o = std::make_shared<ReconstructCommandOptions>();
            app.add_option("--rig", o->rig, "rig.json")->required();
            app.add_option("--obs", o->obs, "Take folder (obs.csv + take.json)")->required();
            app.add_option("--out", o->output, "Output folder")->required();
            app.add_flag("--labelled", o->labelled,
                         "Observations carry labels and confidences: confidence-weighted triangulation");
            app.add_option("--min-weight", o->labelled_options.min_weight,
                           "--labelled: least confidence of a view used")
                ->capture_default_str();
            app.add_option("--max-reprojection-px", o->labelled_options.max_reprojection_px,
                           "--labelled: largest mean reprojection error of a point; cameras are excluded "
                           "until it holds")
                ->capture_default_str();
            app.add_option("--min-cameras", o->labelled_options.min_num_cameras,
                           "--labelled: fewest cameras of a point")
                ->capture_default_str();
            app.add_option("--max-view-error-px", o->options.new_points.triangulation.max_reprojection_px,
                           "Unlabelled: a view beyond this (pixels) is dropped from its point")
                ->capture_default_str();
            app.add_option("--min-cameras-new", o->options.new_points.min_cameras,
                           "Unlabelled: cameras a new marker needs")
                ->capture_default_str();
            app.add_option("--marker-diameter-m", o->options.marker_diameter_m,
                           "Unlabelled: marker diameter (metres), against which blobs are flagged merged")
                ->capture_default_str();
            app.add_option("--merged-diameter-factor", o->options.merged_diameter_factor,
                           "Unlabelled: a blob this many times a marker's projected diameter is merged")
                ->capture_default_str();
            app.add_option("--max-gap-frames", o->options.max_gap_frames,
                           "Unlabelled: frames a track may miss before it ends")
                ->capture_default_str();
            app.add_flag("--no-undistort", o->no_undistort,
                         "--labelled: raw pixels with the pinhole part of each camera (no distortion)");
            return [o]() { return Reconstruct(*o); };
          }};
}

}  // namespace mocap::apps
