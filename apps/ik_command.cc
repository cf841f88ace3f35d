// mocap ik --model SUBJECT --markers FILE [--rate HZ] [--threads N] --out OUT: joint angles for every frame
// of a labelled marker file (ik/inverse_kinematics.h). Writes OUT/motion.bvh (centimetres), angles.csv +
// root.csv (the guide's joint-motion contract), model_markers.csv (the model's markers at the solved poses,
// in the markers-CSV contract) and report.json: per frame the RMS and largest marker error and the worst
// marker (as OpenSim's IK reports them), the totals, what was left out, the time; for a model with named
// coordinates (an OpenSim model from mocap import-model), coordinates.mot (OpenSim's storage format,
// degrees and metres); euler_angles.csv, every joint's local rotation as Cardan angles in degrees
// (core/euler_angles.h), in the order of --euler-order (default xzy: flexion, abduction, axial rotation in
// the full-body model's frames; JOINT=ORDER entries set one joint's). --opensim solves OpenSim's problem: weighted least squares of the markers and the
// coordinate tasks, no robust loss, no prior, nothing left out.
// Exit 1 when no frame could be solved.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/marker_file.h"
#include "core/error.h"
#include "core/io/bvh.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/mot.h"
#include "core/io/motion_csv.h"
#include "core/io/summary_json.h"
#include "ik/inverse_kinematics.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct IkCommandOptions {
  std::string model, markers, output;
  double rate_hz = 0;
  bool opensim = false;
  std::vector<std::string> euler_orders = {"xzy"};
  InverseKinematicsOptions options;
};

// The Cardan order of every joint from --euler-order entries: ORDER for all, JOINT=ORDER for one.
std::vector<EulerOrder> EulerOrders(const KinematicModel& model, const std::vector<std::string>& entries) {
  std::vector<EulerOrder> orders(model.NumJoints(), *ParseEulerOrder("xzy"));
  for (const std::string& entry : entries) {
    const std::size_t eq = entry.find('=');
    const std::string order_text = eq == std::string::npos ? entry : entry.substr(eq + 1);
    const std::optional<EulerOrder> order = ParseEulerOrder(order_text);
    if (!order) throw UsageError("--euler-order '" + entry + "': expected three of x, y, z such as xzy");
    if (eq == std::string::npos) {
      std::fill(orders.begin(), orders.end(), *order);
    } else {
      const auto joint = model.JointIndex(entry.substr(0, eq));
      if (!joint) throw UsageError("--euler-order '" + entry + "': the model has no joint of that name");
      orders[*joint] = *order;
    }
  }
  return orders;
}

int IkRun(IkCommandOptions o) {
  if (o.opensim) {
    o.options.rest_prior_sd_rad = 0;
    o.options.max_marker_jump_m = 0;
    o.options.solver.robust_scale_m = 0;
    o.options.solver.outlier_distance_m = 0;
  }
  try {
    o.options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const KinematicModel model = ReadModelJson(o.model);
  const std::vector<EulerOrder> euler_orders = EulerOrders(model, o.euler_orders);
  const MarkerTrajectories markers = ReadMarkerFile(o.markers, o.rate_hz);
  const InverseKinematics ik = SolveInverseKinematics(model, markers, o.options);
  const InverseKinematicsSummary& s = ik.summary;
  std::cout << s.BriefReport();
  for (const std::string& w : s.warnings) std::cerr << o.markers << ": warning: " << w << "\n";
  if (!s.IsUsable()) throw Error(o.markers, "", s.message);

  MarkerTrajectories model_markers(model.MarkerNames(), markers.NumFrames(), markers.FrameRateHz());
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 0; f < markers.NumFrames(); ++f) {
    const FrameIkFigures& fr = ik.frames[f];
    if (fr.solved) {
      const std::vector<Eigen::Vector3d> x = ModelMarkerPositions(model, ik.q[f]);
      for (int i = 0; i < model.NumMarkers(); ++i) {
        MarkerSample sample;
        sample.position_in_world = x[i];
        model_markers.Set(f, i, sample);
      }
    }
    nlohmann::json entry = {{"frame", f}, {"solved", fr.solved}, {"markers", fr.num_targets}};
    if (fr.solved) {
      entry["rms_m"] = fr.rms_m;
      entry["max_m"] = fr.max_m;
      entry["worst_marker"] = fr.worst_marker >= 0 ? model.marker(fr.worst_marker).name : "";
      entry["iterations"] = fr.iterations;
      if (fr.reinitialised) entry["reinitialised"] = true;
      if (fr.num_dropped) entry["left_out"] = fr.num_dropped;
    }
    frames.push_back(entry);
  }
  nlohmann::json report = StageSummaryToJson(s);
  report["stage"] = "ik";
  report["model"] = o.model;
  report["markers_file"] = o.markers;
  report["frame_rate_hz"] = markers.FrameRateHz();
  report["num_frames"] = s.num_frames;
  report["num_solved"] = s.num_solved;
  report["marker_rms_m"] = s.rms_m;
  report["marker_max_m"] = s.max_m;
  report["mean_iterations"] = s.mean_iterations;
  report["num_reinitialised"] = s.num_reinitialised;
  report["num_root_fallbacks"] = s.num_root_fallbacks;
  report["num_jumps_left_out"] = s.num_jumps_left_out;
  report["num_far_left_out"] = s.num_far_left_out;
  report["num_unused_file_markers"] = s.num_unused_take_markers;
  report["model_markers_missing"] = s.markers_missing;
  report["frames"] = frames;
  report["time_s"] = {{"ik", s.elapsed_s}};
  const fs::path out(o.output);
  fs::create_directories(out);
  WriteBvh((out / "motion.bvh").string(), model, ik.motion, {.length_to_m = 0.01});
  WriteMotionCsv((out / "angles.csv").string(), (out / "root.csv").string(), ik.motion);
  WriteMarkersCsv((out / "model_markers.csv").string(), model_markers);
  WriteEulerAnglesCsv((out / "euler_angles.csv").string(), ik.motion, euler_orders);
  const std::vector<std::string> coordinates = model.CoordinateNames();
  if (!coordinates.empty()) {
    MotTable mot;
    mot.name = "Coordinates";
    mot.in_degrees = true;
    mot.columns = {"time"};
    mot.columns.insert(mot.columns.end(), coordinates.begin(), coordinates.end());
    for (int f = 0; f < markers.NumFrames(); ++f) {
      std::vector<double> row = {f / markers.FrameRateHz()};
      for (const std::string& name : coordinates) {
        const auto ref = model.FindCoordinate(name);
        const bool rotational =
            model.joint(ref->joint).coordinates[ref->index].kind == CoordinateKind::kRotational;
        row.push_back(ik.q[f][ref->q_index] * (rotational ? 180 / M_PI : 1));
      }
      mot.rows.push_back(row);
    }
    WriteMot((out / "coordinates.mot").string(), mot);
  }
  WriteJsonFile((out / "report.json").string(), report);
  std::cout << "wrote " << (out / "motion.bvh").string()
            << ", angles.csv, root.csv, euler_angles.csv, model_markers.csv, report.json\n";
  return kExitSuccess;
}

}  // namespace

Command IkCommand() {
  return {
      "ik", "Joint angles for every frame of a labelled marker file (inverse kinematics)", [](CLI::App& app) {
        auto o = std::make_shared<IkCommandOptions>();
        app.add_option("--model", o->model, "Subject model (mocap-model/1), e.g. from calibrate-subject")
            ->required();
        app.add_option("--markers", o->markers, "Labelled markers: .c3d, .trc or markers.csv")->required();
        app.add_option("--rate", o->rate_hz, "Frame rate of a markers.csv input, Hz");
        app.add_option("--out", o->output, "Output folder")->required();
        app.add_option("--threads", o->options.num_threads, "Threads (0: all cores)")->capture_default_str();
        app.add_option("--robust-scale", o->options.solver.robust_scale_m, "Cauchy loss scale, metres")
            ->capture_default_str();
        app.add_option("--max-jump", o->options.max_marker_jump_m,
                       "A sample this far (metres) off both sides' extrapolations is left out; 0: off")
            ->capture_default_str();
        app.add_option("--euler-order", o->euler_orders,
                       "Cardan order of euler_angles.csv: ORDER for every joint, JOINT=ORDER for one")
            ->capture_default_str();
        app.add_flag("--opensim", o->opensim,
                     "OpenSim's problem: weighted least squares, no robust loss, prior or jump check");
        return [o]() { return IkRun(*o); };
      }};
}

}  // namespace mocap::apps
