// mocap reconstruct --rig rig.json --obs TAKE --out OUT [options]: 3-D marker trajectories from a take.
//   Without --labelled: unlabelled blobs to unlabelled trajectories (reconstruct/reconstruction.h), one per
//     track, gaps inside a track filled by spline (reconstruct/gap_filling.h). Exit 1 when no point was
//     reconstructed.
//   --model MODEL --static STATIC_TAKE: the same reconstruction of both takes; the model's template is fitted
//     to the static's cloud (reconstruct/template_fit.h: pose, segment scales, marker places), the take's
//     tracks are named from it (reconstruct/track_labelling.h), and the named trajectories' gaps filled
//     (rigid from the segment's other markers, else spline). Also writes OUT/subject.json, the subject's
//     labelling template (the model scaled, markers where the static saw them). Exit 1 naming the markers
//     the static could not place, or when the static take's frame rate differs from the take's. And
//     OUT/ghosts.csv: the tracks the labelling left unnamed (ghosts, reflections, markers the model lacks),
//     in markers.csv's format under their track names (a header alone when every track was named).
//   --labelled: the take's observations carry labels and confidences (markerless keypoints, on-board
//     labelling): reconstruct/labelled_triangulation.h, with --min-weight, --max-reprojection-px,
//     --min-cameras and --no-undistort.
// Writes OUT/markers.csv, OUT/markers.c3d, OUT/markers.trc and OUT/report.json (the stage summary; per
// marker: coverage = the share of frames with a sample, mean residual in metres and mean reprojection
// error in pixels; the time).
#include <cmath>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/io/c3d.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/number_format.h"
#include "core/io/rig_json.h"
#include "core/io/summary_json.h"
#include "core/io/take_io.h"
#include "core/io/trc.h"
#include "reconstruct/gap_filling.h"
#include "reconstruct/labelled_triangulation.h"
#include "reconstruct/reconstruction.h"
#include "reconstruct/template_fit.h"
#include "reconstruct/track_labelling.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct ReconstructCommandOptions {
  std::string rig, obs, output;
  std::string model, static_take;  // Labelling with a model.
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

// The tracks no model marker was named after (marker_of_track -1), under their own names.
MarkerTrajectories UnnamedTracks(const MarkerTrajectories& tracks, const std::vector<int>& marker_of_track) {
  std::vector<int> unnamed;
  std::vector<std::string> names;
  for (int t = 0; t < tracks.NumMarkers(); ++t)
    if (marker_of_track[t] < 0) unnamed.push_back(t), names.push_back(tracks.MarkerNames()[t]);
  MarkerTrajectories out(names, tracks.NumFrames(), tracks.FrameRateHz());
  for (int f = 0; f < tracks.NumFrames(); ++f)
    for (std::size_t i = 0; i < unnamed.size(); ++i)
      out.At(f, static_cast<int>(i)) = tracks.At(f, unnamed[i]);
  return out;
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

// report["cameras"]: per camera the blobs in a point's solve, flagged merged (in a solve or not), rejected
// (claimed by no point: ghosts, reflections, markers too few cameras saw); report["blobs"]: their totals.
void AddBlobFigures(const ReconstructionSummary& s, nlohmann::json* report) {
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
  (*report)["cameras"] = cameras;
  (*report)["blobs"] = {{"total", blobs},
                        {"rejected", rejected},
                        {"merged_left_out", s.num_merged_left_out},
                        {"merged_used", s.num_merged_used}};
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
  AddBlobFigures(s, &report);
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

// The static take's template fit, or an error naming the markers it could not place.
struct StaticTemplate {
  KinematicModel subject;
  TemplateFit fit;
  int num_points = 0;
  double seconds = 0;
};

StaticTemplate FitStatic(const ReconstructCommandOptions& o, const CameraRig& rig, const Take& take,
                         const KinematicModel& model) {
  const Take standing = ReadTake(o.static_take);
  if (standing.frame_rate_hz != take.frame_rate_hz) {
    throw Error(o.static_take, "take.json",
                "frame rate " + FormatDouble(standing.frame_rate_hz) + " Hz differs from the take's " +
                    FormatDouble(take.frame_rate_hz) + " Hz (" + o.obs + ")");
  }
  const Reconstruction r = ReconstructTake(standing, rig, o.options);
  if (!r.summary.IsUsable()) throw Error(o.static_take, "", "static take: " + r.summary.message);
  const StaticCloud cloud = StaticCloudFromTracks(r.trajectories);
  TemplateFitOptions options;
  options.fit_segment_scales = true;
  StaticTemplate out{model, FitTemplateToCloud(model, cloud.points, {}, options),
                     static_cast<int>(cloud.points.size()), r.summary.elapsed_s};
  if (!out.fit.unplaced.empty()) {
    std::string names;
    for (const std::string& n : out.fit.unplaced) names += (names.empty() ? "" : ", ") + n;
    throw Error(o.static_take, "",
                "the model's template cannot be fitted: no point within " +
                    std::to_string(std::lround(options.max_marker_distance_m * 1e3)) + " mm for " +
                    std::to_string(out.fit.unplaced.size()) + " of " + std::to_string(model.NumMarkers()) +
                    " markers: " + names);
  }
  out.subject = SubjectTemplate(model, cloud.points, out.fit);
  return out;
}

int ReconstructWithModel(const ReconstructCommandOptions& o, const CameraRig& rig, const Take& take) {
  const KinematicModel model = ReadModelJson(o.model);
  const StaticTemplate fitted = FitStatic(o, rig, take, model);
  std::cout << "static: " << fitted.num_points << " points, template fitted to " << fitted.fit.rms_m * 1e3
            << " mm RMS\n";
  const Reconstruction r = ReconstructTake(take, rig, o.options);
  std::cout << r.summary.BriefReport();
  if (!r.summary.IsUsable()) throw Error(o.obs, "", r.summary.message);
  TrackLabelling l = LabelTracks(r.trajectories, fitted.subject, fitted.fit.q, {});
  std::cout << l.summary.BriefReport("labelling") << ": " << l.summary.num_named_tracks << " of "
            << l.summary.num_tracks << " tracks named\n";
  if (!l.summary.IsUsable()) throw Error(o.obs, "", l.summary.message);
  GapFillingOptions fill;
  fill.rigid_groups = RigidGroupsFromModel(model);
  const GapFillingSummary filled = FillGaps(l.markers, fill);

  nlohmann::json report = StageSummaryToJson(l.summary);
  report["stage"] = "reconstruct";
  report["mode"] = "model";
  report["model"] = o.model;
  report["static"] = {{"take", o.static_take},
                      {"points", fitted.num_points},
                      {"template_rms_m", fitted.fit.rms_m},
                      {"segment_scale", nlohmann::json::object()}};
  for (int j = 0; j < model.NumJoints(); ++j)
    report["static"]["segment_scale"][model.joint(j).name] = fitted.fit.segment_scale[j];
  report["num_frames"] = r.summary.num_frames;
  report["num_tracks"] = l.summary.num_tracks;
  report["num_named_tracks"] = l.summary.num_named_tracks;
  report["num_names_withdrawn"] = l.summary.num_names_withdrawn;
  report["num_track_samples"] = l.summary.num_samples;
  report["num_unnamed_samples"] = l.summary.num_unnamed_samples;
  report["never_named"] = l.summary.never_named;
  report["mean_residual_m"] = r.summary.mean_residual_m;
  report["mean_reprojection_px"] = r.summary.mean_reprojection_px;
  AddBlobFigures(r.summary, &report);
  report["markers"] = MarkersJson(l.markers);
  for (std::size_t m = 0; m < filled.markers.size(); ++m) {
    const MarkerGapFigures& g = filled.markers[m];
    report["markers"][m]["gaps"] = {{"found", g.gaps_found},
                                    {"filled_rigid", g.gaps_filled_rigid},
                                    {"filled_spline", g.gaps_filled_spline},
                                    {"filled_mixed", g.gaps_filled_mixed},
                                    {"samples_filled", g.samples_filled_rigid + g.samples_filled_spline},
                                    {"samples_left", g.samples_left}};
  }
  report["gaps"] = {{"found", filled.total.gaps_found},
                    {"filled_rigid", filled.total.gaps_filled_rigid},
                    {"filled_spline", filled.total.gaps_filled_spline},
                    {"filled_mixed", filled.total.gaps_filled_mixed},
                    {"samples_left", filled.total.samples_left}};
  report["time_s"] = {{"static", fitted.seconds},
                      {"reconstruction", r.summary.elapsed_s},
                      {"labelling", l.summary.elapsed_s},
                      {"gap_filling", filled.elapsed_s}};
  const fs::path out = o.output;
  fs::create_directories(out);
  WriteMarkers(out, l.markers);
  WriteModelJson((out / "subject.json").string(), fitted.subject);
  WriteMarkersCsv((out / "ghosts.csv").string(), UnnamedTracks(r.trajectories, l.marker_of_track));
  WriteJsonFile((out / "report.json").string(), report);
  std::cout << "wrote " << (out / "markers.csv").string()
            << ", markers.c3d, markers.trc, subject.json, ghosts.csv, report.json\n";
  return kExitSuccess;
}

int Reconstruct(const ReconstructCommandOptions& o) {
  const CameraRig rig = ReadRigJson(o.rig);
  const Take take = ReadTake(o.obs);
  if (o.labelled && !o.model.empty()) throw UsageError("--labelled takes no --model: its points are named");
  if (o.labelled) return ReconstructLabelled(o, rig, take);
  try {
    o.options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (o.model.empty() != o.static_take.empty()) throw UsageError("--model and --static go together");
  if (!o.model.empty()) return ReconstructWithModel(o, rig, take);
  return ReconstructUnlabelled(o, rig, take);
}

}  // namespace

Command ReconstructCommand() {
  return {"reconstruct", "3-D marker trajectories from a take's 2-D observations", [](CLI::App& app) {
            auto o = std::make_shared<ReconstructCommandOptions>();
            app.add_option("--rig", o->rig, "rig.json")->required();
            app.add_option("--obs", o->obs, "Take folder (obs.csv + take.json)")->required();
            app.add_option("--out", o->output, "Output folder")->required();
            app.add_option("--model", o->model,
                           "Model (mocap-model/1) whose markers name the trajectories; with --static");
            app.add_option("--static", o->static_take, "Static take of the subject (obs.csv + take.json)");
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
