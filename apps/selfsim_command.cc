// mocap selfsim A --out DIR: the self-similarity matrix of one motion (or marker take, for d^p) as selfsim.png
// and selfsim.bin, with report.json. When the matrix is over the memory budget (--max-memory, default half
// the machine's memory), its rows are computed in blocks and pooled into selfsim.png as they go, and
// selfsim.bin is not written (report.json says why).
//
// selfsim.bin: apps/matrix_file.h's format; value (i, j) is the cost between frames i and j.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "apps/compare_input.h"
#include "apps/cost_matrix_image.h"
#include "apps/matrix_file.h"
#include "apps/memory_budget.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/stopwatch.h"
#include "similarity/cost_pooling.h"
#include "similarity/pose_features.h"

namespace mocap::apps {

namespace {

struct SelfsimArgs {
  std::string a, skeleton, model, out;
  double rate_hz = 0;
  CostCommandOptions cost;
  MatrixOutputOptions output;
};

int RunSelfsim(const SelfsimArgs& args) {
  namespace fs = std::filesystem;
  const Stopwatch start;
  const std::int64_t budget = args.output.BudgetBytes();
  const CostFigureSize figure_size = args.output.FigureSize();
  const CostPooling pooling = args.output.Pooling();
  const CompareInput input = ReadCompareInput(args.a, {args.skeleton, args.model, args.rate_hz});
  CheckCostApplies(input, args.cost.cost);
  const PoseFeatures& f = input.features;
  const CostOptions options = args.cost.Resolve(f.joint_names);
  const int n = f.NumFrames();
  const std::int64_t matrix_bytes = static_cast<std::int64_t>(n) * n * 8 * 2;  // The matrix and its file.
  const bool whole = matrix_bytes <= budget;
  const Stopwatch t_cost;
  PooledCostMatrix pooled;
  CostMatrix s;
  if (whole) {
    s = ComputeSelfSimilarityMatrix(f, options);
    pooled = PoolCostMatrix(s, figure_size.MaxCells(), pooling);
  } else {
    pooled = PoolLocalCost(*MakeLocalCost(f, f, options), figure_size.MaxCells(), pooling);
  }
  const double cost_s = t_cost.ElapsedS();
  fs::create_directories(args.out);
  const std::string name = TakeName(args.a);
  CostFigureLabels labels{name, name, CostLabel(options), "Self-similarity of " + name};
  labels.a_rate_hz = labels.b_rate_hz = f.frame_rate_hz;
  const Stopwatch t_figure;
  WriteCostMatrixPng(fs::path(args.out) / "selfsim.png", pooled, {}, labels, figure_size);
  const double figure_s = t_figure.ElapsedS();
  if (whole)
    WriteFileAtomically(fs::path(args.out) / "selfsim.bin",
                        EncodeMatrixFile(static_cast<int>(s.rows()), static_cast<int>(s.cols()), s.data()));
  nlohmann::json report = {
      {"a", args.a},
      {"a_kind", CompareInputKindName(input.kind)},
      {"frames", n},
      {"num_joints", f.NumJoints()},
      {"measure", CostMeasureName(options.measure)},
      {"rho", args.cost.rho},
      {"cost_min", pooled.cost_min},
      {"cost_max", pooled.cost_max},
      {"binary", whole ? nlohmann::json("selfsim.bin") : nlohmann::json(nullptr)},
      {"strategy",
       {{"name", whole ? "full" : "streamed"},
        {"reason", whole
                       ? "the matrix and its file take " + FormatBytes(matrix_bytes) +
                             ", within the budget of " + FormatBytes(budget)
                       : "the matrix and its file would take " + FormatBytes(matrix_bytes) +
                             ", over the budget of " + FormatBytes(budget) +
                             ": rows computed in blocks and pooled into selfsim.png; selfsim.bin not written "
                             "(raise --max-memory to write it)"},
        {"memory_budget_bytes", budget}}},
      {"figure",
       {{"file", "selfsim.png"}, {"pooling", CostPoolingName(pooled.pooling)}, {"factor", pooled.factor}}},
      {"timings_s", {{"cost_matrix", cost_s}, {"figure", figure_s}, {"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << "self-similarity " << n << " x " << n << " (" << CostMeasureName(options.measure) << ", "
            << (whole ? "full" : "streamed, no selfsim.bin") << ") in " << cost_s << " s\n";
  return kExitSuccess;
}

}  // namespace

Command SelfsimCommand() {
  return {
      "selfsim", "Self-similarity matrix of one motion or marker take: selfsim.png, selfsim.bin, report.json",
      [](CLI::App& app) {
        auto args = std::make_shared<SelfsimArgs>();
        app.add_option("A", args->a, "Motion (.bvh, .amc, angles.csv) or markers (.c3d, .trc, .csv)")
            ->required();
        app.add_option("--skeleton", args->skeleton, "ASF skeleton (default: the .asf beside the .amc)");
        app.add_option("--model", args->model, "Model (mocap-model/1) of an angles.csv");
        app.add_option("--rate", args->rate_hz, "Frame rate (Hz) of an angles.csv or markers.csv");
        args->cost.Add(app);
        args->output.Add(app, "selfsim.png");
        app.add_option("--out", args->out, "Output folder")->required();
        app.footer(
            "selfsim.bin: \"MOCAPMAT\", uint32 version 1, uint32 rows, uint32 cols, uint32 type 1 (float64), "
            "then rows*cols little-endian float64, row-major.");
        return [args]() { return RunSelfsim(*args); };
      }};
}

}  // namespace mocap::apps
