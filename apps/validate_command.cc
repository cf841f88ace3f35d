// mocap validate --truth SESSION --results OUT [--out DIR]: the results of `mocap pipeline` (OUT) scored
// against a simulated session's truth (SESSION/truth, SESSION/takes/<take>/truth), written to
// DIR/validation.json (DIR = OUT by default) with the keys the pipeline issue lists, and printed as tables:
//   calibration: max_centre_error_m, max_rotation_error_deg, max_focal_error_rel, rms_reprojection_px
//     (OUT/calibration/rig.json against SESSION/truth/rig.json, cameras by name, in the world the L-frame set);
//     max_shape_centre_error_m, the largest centre error after the best rigid alignment of the centres with
//     the truth's (the rig's shape, which no world frame can do better than), and, from a wand calibration's
//     report, predicted_shape_centre_error_median_m and _p95_m, the median and 95th percentile of that
//     largest error that its covariance predicts
//   reconstruction.<take>: rms_error_m (measured samples rightly named), correct_fraction (true marker-frames
//     with a sample of that name within kNearM), wrong_fraction (samples farther from their name's truth),
//     swaps (a trajectory going from its marker to elsewhere between two frames), ghost_fraction (samples
//     near no true marker)
//   subject: max_segment_length_error_m (|offset_in_parent|), max_marker_offset_error_m
//   ik.<take>: joint_angle_rms_deg over the joints the marker set observes (geodesic angle of each local
//     rotation), marker_rms_m (from the IK report), per_joint_deg
//   comparison.<a>__<b>.<cost> for every OUT/compare/<a>__<b>_<cost>/path.csv (a_frame,b_frame: A the rows,
//     B the columns of the cost matrix): the path's shape, path_slope (frames of B per frame of A from its
//     first to its last cell: above 1 the path is more horizontal than vertical), horizontal_steps
//     (B advances alone), vertical_steps (A alone), diagonal_steps; and where the session knows the warp
//     (SESSION/pairs/<a>__<b>/warp.csv, b_frame,a_frame: where frame b of B falls on A's timeline)
//     mean_frame_error and max_frame_error over the frames of B: |mean of the path's A frames at b - true A
//     frame|, in frames of A
// Stages whose results are absent are left out.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "calib/rig_shape_covariance.h"
#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/dtw_path_csv.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/rig_json.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

constexpr double kNearM = 0.02;  // A sample this close to its name's true marker is that marker.

struct ValidateOptions {
  std::string truth, results, output;
};

nlohmann::json ValidateCalibration(const fs::path& truth, const fs::path& results) {
  const CameraRig t = ReadRigJson((truth / "truth" / "rig.json").string());
  const CameraRig r = ReadRigJson((results / "calibration" / "rig.json").string());
  double centre = 0, rotation = 0, focal = 0;
  std::vector<Eigen::Vector3d> centres, true_centres;
  for (const Camera& c : r.cameras) {
    const auto k = t.IndexOf(c.name);
    if (!k)
      throw Error((results / "calibration" / "rig.json").string(), "cameras",
                  "'" + c.name + "' is not in the truth");
    const Camera& tc = t.cameras[*k];
    centres.push_back(c.CentreInWorld());
    true_centres.push_back(tc.CentreInWorld());
    centre = std::max(centre, (c.CentreInWorld() - tc.CentreInWorld()).norm());
    rotation = std::max(rotation,
                        c.cam_from_world.rotation.angularDistance(tc.cam_from_world.rotation) * 180 / M_PI);
    focal = std::max(focal, std::abs(c.fx_px() / tc.fx_px() - 1));
  }
  nlohmann::json j = {
      {"max_centre_error_m", centre}, {"max_rotation_error_deg", rotation}, {"max_focal_error_rel", focal}};
  if (!centres.empty()) {
    const Rigid3d truth_from_rig = BestRigidAlignment(centres, true_centres);
    double shape = 0;
    for (std::size_t k = 0; k < centres.size(); ++k)
      shape = std::max(shape, (truth_from_rig * centres[k] - true_centres[k]).norm());
    j["max_shape_centre_error_m"] = shape;
  }
  const fs::path report = results / "calibration" / "report.json";
  if (fs::exists(report)) {
    const nlohmann::json calibration = ReadJsonFile(report.string());
    j["rms_reprojection_px"] = calibration.value("rms_reprojection_px", 0.0);
    if (calibration.value("largest_centre_error_median_m", 0.0) > 0) {
      j["predicted_shape_centre_error_median_m"] = calibration["largest_centre_error_median_m"];
      j["predicted_shape_centre_error_p95_m"] = calibration.value("largest_centre_error_p95_m", 0.0);
    }
  }
  return j;
}

double FrameRate(const fs::path& take) {
  return ReadJsonFile((take / "take.json").string()).at("frame_rate_hz");
}

nlohmann::json ValidateReconstruction(const fs::path& truth_take, const fs::path& markers_csv) {
  const double rate = FrameRate(truth_take);
  const MarkerTrajectories truth = ReadMarkersCsv((truth_take / "truth" / "markers.csv").string(), rate);
  const MarkerTrajectories got = ReadMarkersCsv(markers_csv.string(), rate, truth.NumFrames());
  long long truth_frames = 0, correct = 0, samples = 0, wrong = 0, ghosts = 0, swaps = 0, measured = 0;
  double sum_sq = 0;
  for (int m = 0; m < got.NumMarkers(); ++m) {
    const std::optional<int> t = truth.IndexOf(got.MarkerNames()[m]);
    bool was_right = false;
    for (int f = 0; f < got.NumFrames(); ++f) {
      const auto& s = got.At(f, m);
      if (!s) continue;
      ++samples;
      const bool right =
          t && truth.At(f, *t) && (s->position_in_world - truth.At(f, *t)->position_in_world).norm() < kNearM;
      if (!right) {
        ++wrong;
        if (was_right) ++swaps;
        bool near_any = false;
        for (int k = 0; k < truth.NumMarkers() && !near_any; ++k)
          near_any =
              truth.At(f, k) && (s->position_in_world - truth.At(f, k)->position_in_world).norm() < kNearM;
        ghosts += !near_any;
      } else if (!s->filled) {
        sum_sq += (s->position_in_world - truth.At(f, *t)->position_in_world).squaredNorm();
        ++measured;
      }
      was_right = right;
    }
  }
  for (int k = 0; k < truth.NumMarkers(); ++k) {
    const std::optional<int> m = got.IndexOf(truth.MarkerNames()[k]);
    for (int f = 0; f < truth.NumFrames(); ++f) {
      if (!truth.At(f, k)) continue;
      ++truth_frames;
      if (m && got.At(f, *m) &&
          (got.At(f, *m)->position_in_world - truth.At(f, k)->position_in_world).norm() < kNearM)
        ++correct;
    }
  }
  auto share = [](long long a, long long b) { return b ? double(a) / b : 0.0; };
  return {{"rms_error_m", measured ? std::sqrt(sum_sq / measured) : 0.0},
          {"correct_fraction", share(correct, truth_frames)},
          {"wrong_fraction", share(wrong, samples)},
          {"swaps", swaps},
          {"ghost_fraction", share(ghosts, samples)},
          {"samples", samples},
          {"truth_marker_frames", truth_frames}};
}

nlohmann::json ValidateSubject(const KinematicModel& truth, const KinematicModel& got) {
  double segment = 0, marker = 0;
  for (int j = 1; j < got.NumJoints(); ++j) {
    const auto k = truth.JointIndex(got.joint(j).name);
    if (k)
      segment = std::max(
          segment, std::abs(got.joint(j).offset_in_parent.norm() - truth.joint(*k).offset_in_parent.norm()));
  }
  for (int i = 0; i < got.NumMarkers(); ++i) {
    const auto k = truth.MarkerIndex(got.marker(i).name);
    if (k)
      marker =
          std::max(marker, (got.marker(i).offset_in_segment - truth.marker(*k).offset_in_segment).norm());
  }
  return {{"max_segment_length_error_m", segment}, {"max_marker_offset_error_m", marker}};
}

nlohmann::json ValidateIk(const KinematicModel& subject, const fs::path& truth_take, const fs::path& ik) {
  const double rate = FrameRate(truth_take);
  const Motion truth =
      ReadMotionCsv((truth_take / "truth" / "angles.csv").string(),
                    (truth_take / "truth" / "root.csv").string(), subject.JointNames(), rate);
  const Motion got =
      ReadMotionCsv((ik / "angles.csv").string(), (ik / "root.csv").string(), subject.JointNames(), rate);
  std::vector<bool> observed(subject.NumJoints(), false);
  for (const Marker& m : subject.markers())
    for (int j = m.segment; j >= 0; j = subject.joint(j).parent) observed[j] = true;
  nlohmann::json per_joint = nlohmann::json::object();
  double sum = 0;
  long long n = 0;
  const int frames = std::min(truth.NumFrames(), got.NumFrames());
  for (int j = 0; j < subject.NumJoints(); ++j) {
    double joint_sum = 0;
    for (int f = 0; f < frames; ++f) {
      const double a = got.LocalRotation(f, j).angularDistance(truth.LocalRotation(f, j)) * 180 / M_PI;
      joint_sum += a * a;
    }
    per_joint[subject.joint(j).name] = frames ? std::sqrt(joint_sum / frames) : 0.0;
    if (observed[j]) sum += joint_sum, n += frames;
  }
  nlohmann::json j = {{"joint_angle_rms_deg", n ? std::sqrt(sum / n) : 0.0}, {"per_joint_deg", per_joint}};
  if (fs::exists(ik / "report.json"))
    j["marker_rms_m"] = ReadJsonFile((ik / "report.json").string()).value("marker_rms_m", 0.0);
  std::vector<std::string> unobserved;
  for (int k = 0; k < subject.NumJoints(); ++k)
    if (!observed[k]) unobserved.push_back(subject.joint(k).name);
  j["joints_without_markers"] = unobserved;
  return j;
}

nlohmann::json PathShape(const std::vector<std::pair<int, int>>& cells) {
  long long horizontal = 0, vertical = 0, diagonal = 0;
  for (std::size_t k = 1; k < cells.size(); ++k) {
    const bool da = cells[k].first != cells[k - 1].first, db = cells[k].second != cells[k - 1].second;
    horizontal += db && !da, vertical += da && !db, diagonal += da && db;
  }
  const int span_a = cells.back().first - cells.front().first,
            span_b = cells.back().second - cells.front().second;
  return {{"path_slope", span_a > 0 ? double(span_b) / span_a : 0.0},
          {"horizontal_steps", horizontal},
          {"vertical_steps", vertical},
          {"diagonal_steps", diagonal},
          {"path_length", cells.size()}};
}

// Adds mean_frame_error and max_frame_error to `shape` (see the top of the file).
void ScoreAgainstWarp(const fs::path& warp_csv, const fs::path& path_csv,
                      const std::vector<std::pair<int, int>>& cells, nlohmann::json& shape) {
  std::map<int, std::pair<double, int>> a_sum_at_b;  // b -> (sum of the path's a frames, count).
  for (const auto& [a, b] : cells) a_sum_at_b[b].first += a, ++a_sum_at_b[b].second;
  CsvReader csv(warp_csv.string());
  const int cb = csv.RequireColumn("b_frame"), ca = csv.RequireColumn("a_frame");
  double sum = 0, max = 0;
  long long n = 0;
  while (csv.Next()) {
    const auto it = a_sum_at_b.find(csv.Int(cb));
    if (it == a_sum_at_b.end())
      throw Error(path_csv.string(), "",
                  "the path has no cell at frame " + std::string(csv.Field(cb)) + " of B, which " +
                      csv.Where() + " has");
    const double error = std::abs(it->second.first / it->second.second - csv.Double(ca));
    sum += error, max = std::max(max, error), ++n;
  }
  if (!n) throw Error(warp_csv.string(), "", "the warp has no frames");
  shape["mean_frame_error"] = sum / n;
  shape["max_frame_error"] = max;
  shape["num_b_frames"] = n;
}

// comparison.<a>__<b>.<cost> for every compare output of the results.
nlohmann::json ValidateComparisons(const fs::path& truth, const fs::path& results) {
  nlohmann::json j = nlohmann::json::object();
  if (!fs::is_directory(results / "compare")) return j;
  for (const fs::directory_entry& e : fs::directory_iterator(results / "compare")) {
    const std::string name = e.path().filename().string();
    const std::size_t cut = name.rfind('_');
    const fs::path path_csv = e.path() / "path.csv";
    if (cut == std::string::npos || cut == 0 || !fs::exists(path_csv)) continue;
    const std::string pair = name.substr(0, cut), cost = name.substr(cut + 1);
    const std::vector<std::pair<int, int>> cells = ReadDtwPathCsv(path_csv);
    nlohmann::json shape = PathShape(cells);
    const fs::path warp = truth / "pairs" / pair / "warp.csv";
    if (fs::exists(warp)) ScoreAgainstWarp(warp, path_csv, cells, shape);
    j[pair][cost] = shape;
  }
  return j;
}

int Validate(const ValidateOptions& o) {
  const fs::path truth(o.truth), results(o.results);
  if (!fs::is_directory(truth / "truth"))
    throw Error(o.truth, "", "no truth/ folder: not a simulated session");
  nlohmann::json v = nlohmann::json::object();
  if (fs::exists(results / "calibration" / "rig.json"))
    v["calibration"] = ValidateCalibration(truth, results);
  for (const fs::directory_entry& e : fs::directory_iterator(results / "takes")) {
    const std::string take = e.path().filename().string();
    const fs::path markers = e.path() / "reconstruct" / "markers.csv";
    if (fs::exists(markers) && fs::exists(truth / "takes" / take / "truth" / "markers.csv"))
      v["reconstruction"][take] = ValidateReconstruction(truth / "takes" / take, markers);
  }
  const fs::path subject_path = results / "subject" / "subject.json";
  if (fs::exists(subject_path)) {
    const KinematicModel subject = ReadModelJson(subject_path.string());
    v["subject"] = ValidateSubject(ReadModelJson((truth / "truth" / "model.json").string()), subject);
    for (const fs::directory_entry& e : fs::directory_iterator(results / "takes")) {
      const std::string take = e.path().filename().string();
      if (fs::exists(e.path() / "ik" / "angles.csv") &&
          fs::exists(truth / "takes" / take / "truth" / "angles.csv"))
        v["ik"][take] = ValidateIk(subject, truth / "takes" / take, e.path() / "ik");
    }
  }
  if (nlohmann::json c = ValidateComparisons(truth, results); !c.empty()) v["comparison"] = c;
  const fs::path out = o.output.empty() ? results : fs::path(o.output);
  fs::create_directories(out);
  WriteJsonFile((out / "validation.json").string(), v);
  // Tables.
  if (v.contains("calibration")) {
    const auto& c = v["calibration"];
    std::printf(
        "calibration: centres within %.2f mm, orientations within %.3f deg, focal lengths within %.4f%%, RMS "
        "%.3f px\n",
        c["max_centre_error_m"].get<double>() * 1e3, c["max_rotation_error_deg"].get<double>(),
        c["max_focal_error_rel"].get<double>() * 100, c.value("rms_reprojection_px", 0.0));
    if (c.contains("max_shape_centre_error_m")) {
      std::printf("  the rig's shape (after the best rigid alignment with the truth): centres within %.2f mm",
                  c["max_shape_centre_error_m"].get<double>() * 1e3);
      if (c.contains("predicted_shape_centre_error_median_m"))
        std::printf(", predicted %.2f mm (median; 95%% below %.2f mm)",
                    c["predicted_shape_centre_error_median_m"].get<double>() * 1e3,
                    c.value("predicted_shape_centre_error_p95_m", 0.0) * 1e3);
      std::printf("\n");
    }
  }
  if (v.contains("reconstruction")) {
    std::printf("%-14s %10s %10s %10s %6s %10s\n", "reconstruction", "RMS [mm]", "correct", "wrong", "swaps",
                "ghosts");
    for (const auto& [take, r] : v["reconstruction"].items())
      std::printf("%-14s %10.3f %10.5f %10.5f %6lld %10.5f\n", take.c_str(),
                  r["rms_error_m"].get<double>() * 1e3, r["correct_fraction"].get<double>(),
                  r["wrong_fraction"].get<double>(), r["swaps"].get<long long>(),
                  r["ghost_fraction"].get<double>());
  }
  if (v.contains("subject"))
    std::printf("subject: segment lengths within %.1f mm, marker offsets within %.1f mm\n",
                v["subject"]["max_segment_length_error_m"].get<double>() * 1e3,
                v["subject"]["max_marker_offset_error_m"].get<double>() * 1e3);
  if (v.contains("ik")) {
    std::printf("%-14s %12s %14s\n", "ik", "angles [deg]", "markers [mm]");
    for (const auto& [take, r] : v["ik"].items())
      std::printf("%-14s %12.3f %14.3f\n", take.c_str(), r["joint_angle_rms_deg"].get<double>(),
                  r.value("marker_rms_m", 0.0) * 1e3);
  }
  if (v.contains("comparison")) {
    std::printf("%-28s %-7s %8s %8s %8s %12s %12s\n", "comparison", "cost", "slope", "horiz.", "vert.",
                "mean [fr]", "max [fr]");
    for (const auto& [pair, costs] : v["comparison"].items()) {
      for (const auto& [cost, c] : costs.items()) {
        auto frames = [&](const char* key) {
          char text[32] = "-";
          if (c.contains(key)) std::snprintf(text, sizeof text, "%.2f", c[key].get<double>());
          return std::string(text);
        };
        std::printf("%-28s %-7s %8.3f %8lld %8lld %12s %12s\n", pair.c_str(), cost.c_str(),
                    c["path_slope"].get<double>(), c["horizontal_steps"].get<long long>(),
                    c["vertical_steps"].get<long long>(), frames("mean_frame_error").c_str(),
                    frames("max_frame_error").c_str());
      }
    }
  }
  std::cout << "wrote " << (out / "validation.json").string() << "\n";
  return kExitSuccess;
}

}  // namespace

Command ValidateCommand() {
  return {"validate", "Score a pipeline's results against a simulated session's truth (validation.json)",
          [](CLI::App& app) {
            auto o = std::make_shared<ValidateOptions>();
            app.add_option("--truth", o->truth, "Simulated session folder (with truth/)")->required();
            app.add_option("--results", o->results, "Output folder of mocap pipeline")->required();
            app.add_option("--out", o->output, "Where validation.json goes (default: the results folder)");
            return [o]() { return Validate(*o); };
          }};
}

}  // namespace mocap::apps
