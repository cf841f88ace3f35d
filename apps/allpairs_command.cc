// mocap allpairs DB --out DIR: the DTW distance (d^q or d^p, similarity/all_pairs.h) between every pair of
// clips of a motion database (core/io/motion_database.h), on all cores, and on several processes or machines
// under mpirun (`mpirun -np N mocap allpairs ...`, apps/process_group.h): the pairs are split by their cell
// counts, each process computes its share, and rank 0 gathers them and writes
//   DIR/distances.bin  the n x n matrix (apps/matrix_file.h), 0 on the diagonal;
//   DIR/clips.csv      index,file: the matrix's rows (files relative to the database);
//   DIR/report.json    pairs, cells, processes, threads, each process's cells and time, skipped files.
// Clips whose joints differ from the first clip's are skipped and reported, as are files that cannot be read.
// --subsample K keeps every K-th frame (120 Hz HDM05 at K = 4 is the relational features' 30 Hz).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command.h"
#include "apps/compare_input.h"
#include "apps/cost_matrix_image.h"
#include "apps/matrix_file.h"
#include "apps/process_group.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/motion_database.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "similarity/all_pairs.h"

namespace mocap::apps {
namespace {
namespace fs = std::filesystem;

struct AllpairsArgs {
  std::string database, skeletons, out;
  int subsample = 1, threads = 0;
  CostCommandOptions cost;
};

// Threads per process: the cores shared by the processes on this machine.
int ThreadsPerProcess(int requested) {
  if (requested > 0) return requested;
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int on_this_machine = local ? std::max(1, std::atoi(local)) : 1;
  return std::max(1, MaxThreads() / on_this_machine);
}

int RunAllpairs(const AllpairsArgs& args) {
  const ProcessGroup& group = Processes();
  const Stopwatch start;
  if (args.subsample < 1) throw UsageError("--subsample must be >= 1, got " + std::to_string(args.subsample));
  const std::vector<MotionDatabaseEntry> entries = ListMotionDatabase(args.database, args.skeletons);
  std::vector<PoseFeatures> clips;
  std::vector<std::string> files;
  nlohmann::json skipped = nlohmann::json::array();
  for (const MotionDatabaseEntry& e : entries) {
    try {
      RequireSkeleton(e);
      const CompareInput input = ReadCompareInput(e.path.string(), {e.skeleton.string(), "", 0});
      CheckCostApplies(input, args.cost.cost);
      if (!clips.empty() && input.features.joint_names != clips[0].joint_names)
        throw Error(e.path.string(), "", "its joints differ from " + files[0] + "'s");
      clips.push_back(SubsampleFrames(input.features, args.subsample));
      files.push_back(e.relative);
    } catch (const Error& ex) {
      skipped.push_back({{"file", e.relative}, {"reason", ex.what()}});
      if (group.IsRoot()) std::cerr << "mocap allpairs: skipped " << ex.what() << "\n";
    }
  }
  if (clips.size() < 2)
    throw Error(
        args.database, "",
        "fewer than two clips to compare (" + std::to_string(entries.size()) + " motion files found)");
  const int n = static_cast<int>(clips.size());
  std::vector<int> frames;
  for (const PoseFeatures& c : clips) frames.push_back(c.NumFrames());
  const std::vector<ClipPair> pairs = AllClipPairs(frames);
  const std::vector<std::vector<int>> share = ScheduleAllPairs(pairs, group.size);
  const std::vector<int>& mine = share[group.rank];
  const CostOptions options = args.cost.Resolve(clips[0].joint_names);
  const int threads = ThreadsPerProcess(args.threads);
  std::vector<double> matrix(static_cast<std::size_t>(n) * n, 0.0);
  const Stopwatch t_compute;
  ComputePairDistances(clips, pairs, mine, options, matrix, threads);
  const double compute_s = t_compute.ElapsedS();
  double my_cells = 0;
  for (int p : mine) my_cells += static_cast<double>(pairs[p].cells);
  group.SumToRoot(matrix);  // Each entry is computed by one process; the others hold 0 there.
  const std::vector<double> cells_of = group.GatherToRoot(my_cells), time_of = group.GatherToRoot(compute_s);
  if (!group.IsRoot()) return kExitSuccess;
  fs::create_directories(args.out);
  WriteFileAtomically(fs::path(args.out) / "distances.bin", EncodeMatrixFile(n, n, matrix.data()));
  std::ostringstream csv;
  csv << "index,file\n";
  for (int i = 0; i < n; ++i) csv << i << ',' << files[i] << '\n';
  WriteFileAtomically(fs::path(args.out) / "clips.csv", csv.str());
  double total_cells = 0;
  for (const ClipPair& p : pairs) total_cells += static_cast<double>(p.cells);
  nlohmann::json processes = nlohmann::json::array();
  for (int r = 0; r < group.size; ++r)
    processes.push_back({{"rank", r}, {"cells", cells_of[r]}, {"compute_s", time_of[r]}});
  const nlohmann::json report = {{"database", args.database},   {"clips", n},
                                 {"skipped", skipped},          {"pairs", pairs.size()},
                                 {"cells", total_cells},        {"measure", CostMeasureName(options.measure)},
                                 {"subsample", args.subsample}, {"distance", "DTW total cost / (M + N)"},
                                 {"process_group", group.kind}, {"threads_per_process", threads},
                                 {"processes", processes},      {"timings_s", {{"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << pairs.size() << " pairs of " << n << " clips (" << total_cells / 1e6 << " M cells, "
            << CostMeasureName(options.measure) << ") on " << group.size << " process"
            << (group.size > 1 ? "es" : "") << " x " << threads << " threads in " << start.ElapsedS()
            << " s\n";
  return kExitSuccess;
}

}  // namespace

Command AllpairsCommand() {
  return {"allpairs",
          "DTW distances between all pairs of a database's clips (all cores; mpirun -np N for more)",
          [](CLI::App& app) {
            auto args = std::make_shared<AllpairsArgs>();
            app.add_option("DB", args->database, "Database folder (BVH, ASF/AMC, IK outputs)")->required();
            app.add_option("--skeletons", args->skeletons, "Extra folder of ASF skeletons for the AMC files");
            app.add_option("--subsample", args->subsample, "Keep every K-th frame")->capture_default_str();
            app.add_option("--threads", args->threads,
                           "Threads per process (default: the cores over the processes on this machine)");
            args->cost.Add(app);
            app.add_option("--out", args->out, "Output folder")->required();
            return [args]() { return RunAllpairs(*args); };
          }};
}

}  // namespace mocap::apps
