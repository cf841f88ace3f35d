// mocap demo: the most complete chain that exists, on the built-in default scenario, run through the same
// commands a user types (so the demo shows exactly what they do):
//   1. mocap simulate --scenario walk-two-speeds --out DIR/capture      a synthetic lab with ground truth
//   2. mocap compare walk_fast walk_slow (truth BVH) --cost quat         d^q cost matrix + DTW
//   3. mocap compare walk_fast walk_slow (truth BVH) --cost points       d^p cost matrix + DTW
// Calibration, reconstruction and inverse kinematics join the chain as those stages land; until then the
// comparison runs on the simulated ground-truth motions.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.h"
#include "core/error.h"

namespace mocap::apps {

namespace {

// Runs `mocap <args...>` in-process through the command table.
int RunCommand(const std::vector<std::string>& args) {
  std::cerr << "\n$ mocap";
  for (const std::string& a : args) std::cerr << " " << a;
  std::cerr << "\n";
  for (const Command& command : Commands()) {
    if (args.front() != command.name) continue;
    CLI::App app(command.summary, command.name);
    const std::function<int()> action = command.setup(app);
    std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11 parses a reversed vector.
    app.parse(reversed);
    return action();
  }
  throw UsageError("demo: no command '" + args.front() + "'");
}

}  // namespace

Command DemoCommand() {
  return {"demo", "Run the demo chain on the built-in default scenario (simulate, then compare)",
          [](CLI::App& app) {
            auto out = std::make_shared<std::string>("out/demo");
            auto seed = std::make_shared<int>(1);
            app.add_option("--out", *out, "Output folder")->capture_default_str();
            app.add_option("--seed", *seed, "Seed of the simulated capture")->capture_default_str();
            return [out, seed]() {
              namespace fs = std::filesystem;
              const fs::path dir(*out);
              const std::string capture = (dir / "capture").string();
              int status = RunCommand({"simulate", "--scenario", "walk-two-speeds", "--seed",
                                       std::to_string(*seed), "--out", capture});
              if (status != kExitSuccess) return status;
              const std::string fast = (dir / "capture/takes/walk_fast/truth/motion.bvh").string();
              const std::string slow = (dir / "capture/takes/walk_slow/truth/motion.bvh").string();
              for (const std::string cost : {"quat", "points"}) {
                status = RunCommand(
                    {"compare", fast, slow, "--cost", cost, "--out", (dir / ("compare_" + cost)).string()});
                if (status != kExitSuccess) return status;
              }
              std::cout << "\ndemo: outputs in " << dir.string() << " (capture/, compare_quat/cost.png, "
                        << "compare_points/cost.png, report.json in each)\n";
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
