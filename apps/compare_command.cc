// mocap compare A B --out DIR: the cost matrix of two motions, their DTW path (or, with --subsequence, where
// A occurs inside B), cost.png, path.csv, report.json and, with --warp, B warped onto A's timeline as BVH.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "apps/cost_matrix_image.h"
#include "core/error.h"
#include "core/io/bvh.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/motion_file.h"
#include "similarity/pose_features.h"
#include "similarity/subsequence_dtw.h"
#include "similarity/warping.h"

namespace mocap::apps {

namespace {

struct CompareArgs {
  std::string a, b, skeleton_a, skeleton_b, joint_map, out, step_weights = "1,1,1";
  CostCommandOptions cost;
  double band = -1;
  double itakura = 0;
  bool subsequence = false;
  int matches = 1;
  bool warp = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DtwStepWeights ParseStepWeights(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument("--step-weights: '" + item + "' is not a number");
    }
  }
  MOCAP_CHECK(values.size() == 3,
              "--step-weights needs three numbers (steps (1,0), (0,1), (1,1)), got '" << text << "'");
  DtwStepWeights w{values[0], values[1], values[2]};
  w.Check();
  return w;
}

// Joint pairs "a_joint,b_joint": A's and B's features restricted to the mapped joints, in the file's order.
void ApplyJointMap(const std::string& path, PoseFeatures& a, PoseFeatures& b) {
  CsvReader csv(path);
  const int ca = csv.RequireColumn("a_joint"), cb = csv.RequireColumn("b_joint");
  std::vector<int> ia, ib;
  auto find = [&](const PoseFeatures& f, int column, const char* which) {
    const std::string name(csv.Field(column));
    for (int j = 0; j < f.NumJoints(); ++j) {
      if (f.joint_names[j] == name) return j;
    }
    csv.Fail(column, std::string("motion ") + which + " has no joint '" + name + "'");
  };
  while (csv.Next()) {
    ia.push_back(find(a, ca, "A"));
    ib.push_back(find(b, cb, "B"));
  }
  if (ia.empty()) throw Error(path, "", "the joint map lists no joints");
  a = SelectJoints(a, ia);
  b = SelectJoints(b, ib);
  b.joint_names = a.joint_names;  // Compared under A's names.
}

int RunCompare(const CompareArgs& args) {
  namespace fs = std::filesystem;
  const auto t_start = std::chrono::steady_clock::now();
  const MotionFile fa = ReadMotionFile(args.a, args.skeleton_a);
  const MotionFile fb = ReadMotionFile(args.b, args.skeleton_b);
  if (fa.motion.NumFrames() == 0) throw Error(args.a, "", "empty motion (no frames)");
  if (fb.motion.NumFrames() == 0) throw Error(args.b, "", "empty motion (no frames)");
  PoseFeatures a = WithInputContext(args.a, "", [&] { return ComputePoseFeatures(fa.model, fa.motion); });
  PoseFeatures b = WithInputContext(args.b, "", [&] { return ComputePoseFeatures(fb.model, fb.motion); });
  if (!args.joint_map.empty()) {
    ApplyJointMap(args.joint_map, a, b);
  } else {
    const std::vector<std::string> mismatch = JointListMismatch(a.joint_names, b.joint_names);
    if (!mismatch.empty()) {
      std::ostringstream message;
      message << "the motions have different skeletons (" << mismatch.size() << " differences):";
      for (std::size_t k = 0; k < std::min<std::size_t>(mismatch.size(), 20); ++k)
        message << "\n  " << mismatch[k];
      if (mismatch.size() > 20) message << "\n  ...";
      message << "\npass --joint-map FILE (CSV a_joint,b_joint) to compare them";
      throw Error(args.b, "", message.str());
    }
  }
  const double read_s = SecondsSince(t_start);
  const CostOptions cost_options = args.cost.Resolve(a.joint_names);
  const auto t_cost = std::chrono::steady_clock::now();
  const CostMatrix cost = ComputeCostMatrix(a, b, cost_options);
  const double cost_s = SecondsSince(t_cost);
  const DtwStepWeights step_weights = ParseStepWeights(args.step_weights);

  nlohmann::json report = {
      {"a", args.a},
      {"b", args.b},
      {"a_frames", a.NumFrames()},
      {"b_frames", b.NumFrames()},
      {"num_joints", a.NumJoints()},
      {"measure", CostMeasureName(cost_options.measure)},
      {"rho", args.cost.rho},
      {"step_weights", {step_weights.vertical, step_weights.horizontal, step_weights.diagonal}},
      {"cost_min", cost.minCoeff()},
      {"cost_max", cost.maxCoeff()}};
  if (cost_options.measure == CostMeasure::kPoints)
    report["points_normalization"] = args.cost.points_normalization;
  DtwPath path;
  const auto t_dtw = std::chrono::steady_clock::now();
  if (args.subsequence) {
    SubsequenceDtwOptions options;
    options.step_weights = step_weights;
    options.num_matches = args.matches;
    const SubsequenceDtwResult r = SubsequenceDtw(cost, options);
    nlohmann::json matches = nlohmann::json::array();
    for (const SubsequenceMatch& m : r.matches) {
      matches.push_back({{"b_start", m.start},
                         {"b_end", m.end},
                         {"cost", m.cost},
                         {"cost_per_path_cell", m.cost_per_path_cell},
                         {"path_length", m.path.size()}});
    }
    report["mode"] = "subsequence";
    report["matches"] = matches;
    path = r.matches.front().path;
    report["total_cost"] = r.matches.front().cost;
    report["normalized_cost"] = r.matches.front().cost_per_path_cell;
    report["path_length"] = path.size();
    std::cout << "best match of A in B: frames " << r.matches.front().start << "-" << r.matches.front().end
              << ", cost " << r.matches.front().cost << "\n";
  } else {
    DtwOptions options;
    options.step_weights = step_weights;
    if (args.band >= 0) {
      options.constraint = DtwConstraint::kSakoeChibaBand;
      options.band_radius = args.band;
    } else if (args.itakura > 0) {
      options.constraint = DtwConstraint::kItakuraParallelogram;
      options.itakura_slope = args.itakura;
    }
    const DtwResult r = Dtw(cost, options);
    path = r.path;
    report["mode"] = "dtw";
    report["band"] = args.band >= 0 ? nlohmann::json(args.band) : nlohmann::json(nullptr);
    if (args.itakura > 0) report["itakura_slope"] = args.itakura;
    report["total_cost"] = r.total_cost;
    report["normalized_cost"] = r.cost_per_path_cell;
    report["cost_per_frame_sum"] = r.cost_per_frame_sum;
    report["path_length"] = r.path.size();
    std::cout << "DTW " << a.NumFrames() << " x " << b.NumFrames() << " ("
              << CostMeasureName(cost_options.measure) << "): total cost " << r.total_cost
              << ", per path cell " << r.cost_per_path_cell << ", path length " << r.path.size() << "\n";
  }
  const double dtw_s = SecondsSince(t_dtw);

  fs::create_directories(args.out);
  const auto t_write = std::chrono::steady_clock::now();
  WriteCostMatrixPng(fs::path(args.out) / "cost.png", cost, path,
                     {TakeName(args.a), TakeName(args.b), CostLabel(cost_options), ""});
  std::string csv = "a_frame,b_frame\n";
  for (const PathCell& cell : path) csv += std::to_string(cell.a) + "," + std::to_string(cell.b) + "\n";
  WriteFileAtomically(fs::path(args.out) / "path.csv", csv);
  if (args.warp) {
    const Motion warped = WarpMotion(fb.motion, path, fa.motion.NumFrames(), fa.motion.FrameRateHz());
    WriteBvh((fs::path(args.out) / "warped.bvh").string(), fb.model, warped);
    report["warped_bvh"] = "warped.bvh";
  }
  report["timings_s"] = {{"read", read_s},
                         {"cost_matrix", cost_s},
                         {"dtw", dtw_s},
                         {"write", SecondsSince(t_write)},
                         {"total", SecondsSince(t_start)}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  return kExitSuccess;
}

}  // namespace

Command CompareCommand() {
  return {
      "compare", "Cost matrix and DTW of two motions (BVH or ASF/AMC): cost.png, path.csv, report.json",
      [](CLI::App& app) {
        auto args = std::make_shared<CompareArgs>();
        app.add_option("A", args->a, "Motion A (.bvh or .amc): rows, vertical axis")->required();
        app.add_option("B", args->b, "Motion B: columns, horizontal axis")->required();
        app.add_option("--skeleton-a", args->skeleton_a, "ASF skeleton of A (default: the .asf beside it)");
        app.add_option("--skeleton-b", args->skeleton_b, "ASF skeleton of B");
        args->cost.Add(app);
        app.add_option("--band", args->band, "Sakoe-Chiba band radius in frames of B (slanted to M/N)");
        app.add_option("--itakura", args->itakura, "Itakura parallelogram with this maximum slope (> 1)");
        app.add_option("--step-weights", args->step_weights,
                       "Weights of the steps (1,0),(0,1),(1,1); 1,1,2 is the symmetric pattern")
            ->capture_default_str();
        app.add_flag("--subsequence", args->subsequence, "Find A inside B (subsequence DTW)");
        app.add_option("--matches", args->matches, "With --subsequence: number of matches to report")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_flag("--warp", args->warp, "Also write B warped onto A's timeline as warped.bvh");
        app.add_option("--joint-map", args->joint_map,
                       "CSV a_joint,b_joint: compare motions with different skeletons on these joint pairs");
        app.add_option("--out", args->out, "Output folder")->required();
        return [args]() { return RunCompare(*args); };
      }};
}

}  // namespace mocap::apps
