// mocap compare A B --out DIR: the local costs of two motions (or marker takes), their DTW path (or, with
// --subsequence, where A occurs inside B), cost.png, path.csv, report.json and, with --warp, B warped onto A's
// timeline as BVH.
//
// Strategy, from the sizes and the memory budget (--max-memory, default half the machine's memory):
//   full       the M x N matrix (8 bytes a cell) and the full DTW, when they fit;
//   linear     the exact path without the matrix: costs computed on demand by chunks of rows, divide and
//              conquer only as far as the budget requires (similarity/dtw_linear_memory.h);
//   multiscale with --multiscale: the approximate multiscale path (similarity/multiscale_dtw.h); with
//              --check-exact the exact path too, and the deviation between them.
// The figure is pooled from the costs as they are computed (similarity/cost_pooling.h), so no strategy needs
// the matrix for it. report.json names the strategy, why, and the time of each stage.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "apps/compare_input.h"
#include "apps/cost_matrix_image.h"
#include "apps/memory_budget.h"
#include "core/error.h"
#include "core/io/bvh.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/stopwatch.h"
#include "similarity/cost_pooling.h"
#include "similarity/dtw_linear_memory.h"
#include "similarity/multiscale_dtw.h"
#include "similarity/pose_features.h"
#include "similarity/subsequence_dtw.h"
#include "similarity/warping.h"

namespace mocap::apps {

namespace {

struct CompareArgs {
  std::string a, b, skeleton_a, skeleton_b, joint_map, out, step_weights = "1,1,1";
  std::string model, strategy = "auto";
  double rate_hz = 0;
  CostCommandOptions cost;
  MatrixOutputOptions output;
  double band = -1;
  double itakura = 0;
  bool subsequence = false;
  int matches = 1;
  bool warp = false;
  bool multiscale = false, check_exact = false;
};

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

DtwOptions MakeDtwOptions(const CompareArgs& args, const DtwStepWeights& step_weights) {
  DtwOptions options;
  options.step_weights = step_weights;
  if (args.band >= 0) {
    options.constraint = DtwConstraint::kSakoeChibaBand;
    options.band_radius = args.band;
  } else if (args.itakura > 0) {
    options.constraint = DtwConstraint::kItakuraParallelogram;
    options.itakura_slope = args.itakura;
  }
  return options;
}

std::int64_t FeatureBytes(const PoseFeatures& f) {
  return static_cast<std::int64_t>(f.NumFrames()) * f.NumJoints() * 7 * 8;
}

// The exact DTW path by the full matrix (when `full`) or in linear memory, pooling the figure on the way.
struct ExactRun {
  DtwResult result;
  PooledCostMatrix pooled;
  CostMatrix matrix;  // Full strategy only.
  double cost_s = 0, dtw_s = 0;
  LinearMemoryDtwSummary linear;
  std::int64_t base_case_cells = 0;
};

ExactRun RunExact(bool full, const PoseFeatures& a, const PoseFeatures& b, const CostOptions& cost_options,
                  const DtwOptions& dtw_options, std::int64_t budget, int max_cells, CostPooling pooling) {
  ExactRun run;
  if (full) {
    const Stopwatch t_cost;
    run.matrix = ComputeCostMatrix(a, b, cost_options);
    run.cost_s = t_cost.ElapsedS();
    const Stopwatch t_dtw;
    run.result = Dtw(run.matrix, dtw_options);
    run.dtw_s = t_dtw.ElapsedS();
    run.pooled = PoolCostMatrix(run.matrix, max_cells, pooling);
    return run;
  }
  const Stopwatch t;
  const std::unique_ptr<LocalCost> cost = MakeLocalCost(a, b, cost_options);
  LinearMemoryDtwOptions options = LinearMemoryDtwOptionsForBudget(a.NumFrames(), b.NumFrames(), budget);
  CostPooler pooler(a.NumFrames(), b.NumFrames(), max_cells, pooling);
  options.observe_first_pass = [&](int i0, int i1, int j0, int j1, const double* block, Eigen::Index stride) {
    pooler.Add(i0, i1, j0, j1, block, stride);
  };
  run.base_case_cells = options.base_case_cells;
  run.result = DtwLinearMemory(*cost, dtw_options, options, &run.linear);
  run.pooled = pooler.Result();
  run.dtw_s = t.ElapsedS();  // Costs and DTW interleave: one time for both.
  return run;
}

int RunCompare(const CompareArgs& args) {
  namespace fs = std::filesystem;
  const Stopwatch t_start;
  const std::int64_t budget = args.output.BudgetBytes();
  const CostFigureSize figure_size = args.output.FigureSize();
  const CostPooling pooling = args.output.Pooling();
  if (args.check_exact && !args.multiscale) throw UsageError("--check-exact needs --multiscale");
  if (args.multiscale && args.subsequence)
    throw UsageError("--multiscale and --subsequence cannot be combined");
  CompareInput ia = ReadCompareInput(args.a, {args.skeleton_a, args.model, args.rate_hz});
  CompareInput ib = ReadCompareInput(args.b, {args.skeleton_b, args.model, args.rate_hz});
  const bool markers = ia.kind == CompareInput::Kind::kMarkers || ib.kind == CompareInput::Kind::kMarkers;
  if (markers && (ia.kind != ib.kind)) {
    throw UsageError("compare a marker take with a marker take (A is " +
                     std::string(CompareInputKindName(ia.kind)) + ", B " + CompareInputKindName(ib.kind) +
                     ")");
  }
  CheckCostApplies(ia, args.cost.cost);
  if (markers && args.warp) throw UsageError("--warp needs motions (BVH, ASF/AMC, angles.csv), not markers");
  if (markers && args.joint_map.empty()) KeepSharedMarkers(ia, ib, args.b);
  PoseFeatures& a = ia.features;
  PoseFeatures& b = ib.features;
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
  const double read_s = t_start.ElapsedS();
  const CostOptions cost_options = args.cost.Resolve(a.joint_names);
  const DtwStepWeights step_weights = ParseStepWeights(args.step_weights);
  const DtwOptions dtw_options = MakeDtwOptions(args, step_weights);
  const int m = a.NumFrames(), n = b.NumFrames();

  // Memory: the features, then the full matrix and its DTW (8 + 1/4 bytes a cell), else the linear solver.
  const std::int64_t cells = static_cast<std::int64_t>(m) * n;
  const std::int64_t features_bytes = FeatureBytes(a) + FeatureBytes(b);
  const std::int64_t full_bytes =
      features_bytes + cells * 8 + cells / 4 + static_cast<std::int64_t>(m + n) * 24;
  const std::int64_t linear_floor = features_bytes + LinearMemoryDtwBytes(m, n, {});
  const bool fits_full = full_bytes <= budget;
  std::string strategy, reason;
  std::ostringstream why;
  // The streamed exact path is the default: it computes each cost once when the budget holds the M N / 4
  // bytes of directions, and never pays for the 8-byte matrix (on this machine, first-touching a 1 GB
  // matrix costs about as much as computing it). The full matrix is for --subsequence, or when asked for.
  if (args.strategy == "full" || (args.strategy == "auto" && args.subsequence)) {
    strategy = "full";
    why << "the " << m << " x " << n << " matrix and its DTW take " << FormatBytes(full_bytes)
        << (args.subsequence ? " (--subsequence needs the whole matrix)" : " (--strategy full)");
    if (!fits_full) {
      throw Error(
          args.out, "",
          "the " + std::to_string(m) + " x " + std::to_string(n) + " cost matrix needs " +
              FormatBytes(full_bytes) + ", more than the memory budget of " + FormatBytes(budget) +
              (args.subsequence ? " (--subsequence needs the whole matrix)" : "") +
              ": raise --max-memory, or drop --strategy full / --subsequence so that the exact path is "
              "found in linear memory (" +
              FormatBytes(linear_floor) + " at least)");
    }
  } else {
    strategy = "linear";
    why << "exact path with the costs computed on demand by chunks of rows (the " << m << " x " << n
        << " matrix, " << FormatBytes(full_bytes) << ", is never held); a budget of " << FormatBytes(budget);
    if (linear_floor > budget) {
      throw Error(args.out, "",
                  "comparing " + std::to_string(m) + " x " + std::to_string(n) + " frames needs at least " +
                      FormatBytes(linear_floor) + " even in linear memory, more than the budget of " +
                      FormatBytes(budget) + ": raise --max-memory");
    }
  }
  if (args.multiscale) strategy = "multiscale";
  reason = why.str();
  const std::int64_t solver_budget = budget - features_bytes;

  nlohmann::json report = {
      {"a", args.a},
      {"b", args.b},
      {"a_kind", CompareInputKindName(ia.kind)},
      {"b_kind", CompareInputKindName(ib.kind)},
      {"a_frames", m},
      {"b_frames", n},
      {"num_joints", a.NumJoints()},
      {"measure", CostMeasureName(cost_options.measure)},
      {"rho", args.cost.rho},
      {"step_weights", {step_weights.vertical, step_weights.horizontal, step_weights.diagonal}}};
  if (markers) {
    report["markers"] = a.joint_names;
    report["a_markers_left_out"] = ia.markers.left_out;
    report["b_markers_left_out"] = ib.markers.left_out;
    report["a_samples_interpolated"] = ia.markers.filled_samples;
    report["b_samples_interpolated"] = ib.markers.filled_samples;
  }
  if (cost_options.measure == CostMeasure::kPoints)
    report["points_normalization"] = args.cost.points_normalization;
  nlohmann::json strategy_json = {{"name", strategy},
                                  {"reason", reason},
                                  {"memory_budget_bytes", budget},
                                  {"full_matrix_bytes", full_bytes},
                                  {"linear_memory_min_bytes", linear_floor}};
  DtwPath path;
  PooledCostMatrix pooled;
  double cost_s = 0, dtw_s = 0;
  const int max_cells = figure_size.MaxCells();
  if (args.subsequence) {
    const Stopwatch t_cost;
    const CostMatrix cost = ComputeCostMatrix(a, b, cost_options);
    cost_s = t_cost.ElapsedS();
    pooled = PoolCostMatrix(cost, max_cells, pooling);
    const Stopwatch t_dtw;
    SubsequenceDtwOptions options;
    options.step_weights = step_weights;
    options.num_matches = args.matches;
    const SubsequenceDtwResult r = SubsequenceDtw(cost, options);
    dtw_s = t_dtw.ElapsedS();
    nlohmann::json matches = nlohmann::json::array();
    for (const SubsequenceMatch& match : r.matches) {
      matches.push_back({{"b_start", match.start},
                         {"b_end", match.end},
                         {"cost", match.cost},
                         {"cost_per_path_cell", match.cost_per_path_cell},
                         {"path_length", match.path.size()}});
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
    DtwResult r;
    if (args.multiscale) {
      if (dtw_options.constraint != DtwConstraint::kNone)
        throw UsageError("--multiscale works without --band or --itakura (it has its own corridor)");
      const Stopwatch t_dtw;
      MultiscaleDtwSummary summary;
      r = MultiscaleDtw(a, b, cost_options, step_weights, {}, &summary);
      dtw_s = t_dtw.ElapsedS();
      strategy_json["levels"] = summary.levels;
      strategy_json["cells_evaluated"] = summary.cells_evaluated;
      // The figure and, with --check-exact, the exact path (whichever way fits) for the deviation.
      const Stopwatch t_exact;
      if (args.check_exact) {
        const ExactRun exact = RunExact(fits_full && args.strategy != "linear", a, b, cost_options,
                                        dtw_options, solver_budget, max_cells, pooling);
        pooled = exact.pooled;
        const PathDeviation d = ComparePaths(exact.result.path, r.path, m);
        strategy_json["exact"] = {{"total_cost", exact.result.total_cost},
                                  {"cost_excess_rel", r.total_cost / exact.result.total_cost - 1},
                                  {"mean_abs_frames", d.mean_abs_frames},
                                  {"max_abs_frames", d.max_abs_frames},
                                  {"seconds", t_exact.ElapsedS()}};
        std::cout << "multiscale vs exact: cost +" << 100 * (r.total_cost / exact.result.total_cost - 1)
                  << "%, path off by " << d.mean_abs_frames << " frames mean, " << d.max_abs_frames
                  << " max\n";
      } else {
        pooled = PoolLocalCost(*MakeLocalCost(a, b, cost_options), max_cells, pooling);
      }
      cost_s = t_exact.ElapsedS();
    } else {
      ExactRun exact =
          RunExact(strategy == "full", a, b, cost_options, dtw_options, solver_budget, max_cells, pooling);
      r = std::move(exact.result);
      pooled = std::move(exact.pooled);
      cost_s = exact.cost_s;
      dtw_s = exact.dtw_s;
      if (strategy == "linear") {
        strategy_json["reason"] =
            reason + (exact.linear.max_depth == 0
                          ? " holds the directions of every cell: one pass, each cost computed once"
                          : " holds the directions of " + std::to_string(exact.base_case_cells) +
                                " cells: divided " + std::to_string(exact.linear.max_depth) + " levels deep");
        strategy_json["cells_evaluated"] = exact.linear.cost_cells_evaluated;
        strategy_json["max_depth"] = exact.linear.max_depth;
        strategy_json["base_case_cells"] = exact.base_case_cells;
      }
    }
    path = r.path;
    report["mode"] = "dtw";
    report["band"] = args.band >= 0 ? nlohmann::json(args.band) : nlohmann::json(nullptr);
    if (args.itakura > 0) report["itakura_slope"] = args.itakura;
    report["total_cost"] = r.total_cost;
    report["normalized_cost"] = r.cost_per_path_cell;
    report["cost_per_frame_sum"] = r.cost_per_frame_sum;
    report["path_length"] = r.path.size();
    std::cout << "DTW " << m << " x " << n << " (" << CostMeasureName(cost_options.measure) << ", "
              << strategy << "): total cost " << r.total_cost << ", per path cell " << r.cost_per_path_cell
              << ", path length " << r.path.size() << "\n";
  }
  report["strategy"] = strategy_json;
  report["cost_min"] = pooled.cost_min;
  report["cost_max"] = pooled.cost_max;

  fs::create_directories(args.out);
  const Stopwatch t_figure;
  CostFigureLabels labels{TakeName(args.a), TakeName(args.b), CostLabel(cost_options), ""};
  labels.a_rate_hz = a.frame_rate_hz;
  labels.b_rate_hz = b.frame_rate_hz;
  WriteCostMatrixPng(fs::path(args.out) / "cost.png", pooled, path, labels, figure_size);
  report["figure"] = {{"file", "cost.png"},
                      {"pooling", CostPoolingName(pooled.pooling)},
                      {"factor", pooled.factor},
                      {"width_px", figure_size.width_px},
                      {"height_px", figure_size.height_px}};
  const double figure_s = t_figure.ElapsedS();
  const Stopwatch t_write;
  std::string csv = "a_frame,b_frame\n";
  for (const PathCell& cell : path) csv += std::to_string(cell.a) + "," + std::to_string(cell.b) + "\n";
  WriteFileAtomically(fs::path(args.out) / "path.csv", csv);
  if (args.warp) {
    const MotionFile& fa = *ia.motion;
    const MotionFile& fb = *ib.motion;
    const Motion warped = WarpMotion(fb.motion, path, fa.motion.NumFrames(), fa.motion.FrameRateHz());
    WriteBvh((fs::path(args.out) / "warped.bvh").string(), fb.model, warped);
    report["warped_bvh"] = "warped.bvh";
  }
  report["timings_s"] = {{"read", read_s},     {"cost_matrix", cost_s},       {"dtw", dtw_s},
                         {"figure", figure_s}, {"write", t_write.ElapsedS()}, {"total", t_start.ElapsedS()}};
  if (strategy == "linear") report["timings_s"]["note"] = "linear: costs and DTW interleave, both in dtw";
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  return kExitSuccess;
}

}  // namespace

Command CompareCommand() {
  return {
      "compare",
      "Cost matrix and DTW of two motions (BVH, ASF/AMC, angles.csv) or marker takes: cost.png, path.csv, "
      "report.json",
      [](CLI::App& app) {
        auto args = std::make_shared<CompareArgs>();
        app.add_option("A", args->a, "Motion A (.bvh, .amc, angles.csv; markers: .c3d, .trc, .csv): rows")
            ->required();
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
        app.add_option("--model", args->model, "Model (mocap-model/1) of angles.csv inputs");
        app.add_option("--rate", args->rate_hz, "Frame rate (Hz) of angles.csv or markers.csv inputs");
        app.add_option("--strategy", args->strategy,
                       "auto, full (the whole matrix) or linear (exact, on demand)")
            ->check(CLI::IsMember({"auto", "full", "linear"}))
            ->capture_default_str();
        app.add_flag("--multiscale", args->multiscale, "Approximate multiscale DTW (fast for long takes)");
        app.add_flag("--check-exact", args->check_exact,
                     "With --multiscale: also the exact path, and report the deviation");
        args->output.Add(app, "cost.png");
        app.add_option("--out", args->out, "Output folder")->required();
        return [args]() { return RunCompare(*args); };
      }};
}

}  // namespace mocap::apps
