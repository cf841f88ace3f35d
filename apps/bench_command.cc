// mocap bench <stage>|all [--json] [--quick] [--frames N]: each stage's kernels timed in one process against
// plain references, printed as a table (or JSON). Stages register in bench/bench_registry.cc.
//
// JSON: {"machine": {"load_average": [1, 5, 15 min], "hardware_threads": n}, "<stage>": [figure, ...]}, each
// figure {"name", "seconds", "work", "unit", "rate_per_s", "note"}, the figure's named values (e.g.
// "bytes_per_observation" in `core`) and, when it was timed against a reference,
// {"reference", "reference_seconds", "ratio"} (ratio = reference_seconds / seconds).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "bench/bench.h"

namespace mocap::apps {

namespace {

void PrintTable(const std::string& stage, const std::vector<bench::BenchFigure>& figures) {
  std::printf("%s\n", stage.c_str());
  std::printf("  %-46s %10s %14s %10s  %s\n", "kernel", "time [s]", "rate", "ratio", "reference / note");
  for (const bench::BenchFigure& f : figures) {
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.3g %s/s", f.Rate(), f.unit.c_str());
    char ratio[32] = "";
    if (f.Ratio() > 0) std::snprintf(ratio, sizeof ratio, "%.1fx", f.Ratio());
    std::printf("  %-46s %10.4g %14s %10s  %s\n", f.name.c_str(), f.seconds, rate, ratio,
                f.reference.empty() ? "" : ("vs " + f.reference).c_str());
    if (!f.note.empty()) std::printf("  %-46s %10s %14s %10s  %s\n", "", "", "", "", f.note.c_str());
    for (const auto& [name, value] : f.values)
      std::printf("  %-46s %10s %14s %10s  %s = %.6g\n", "", "", "", "", name.c_str(), value);
  }
}

nlohmann::json ToJson(const bench::BenchFigure& f) {
  nlohmann::json j = {{"name", f.name}, {"seconds", f.seconds},   {"work", f.work},
                      {"unit", f.unit}, {"rate_per_s", f.Rate()}, {"note", f.note}};
  for (const auto& [name, value] : f.values) j[name] = value;
  if (!f.reference.empty()) {
    j["reference"] = f.reference;
    j["reference_seconds"] = f.reference_seconds;
    j["ratio"] = f.Ratio();
  }
  return j;
}

// The 1, 5 and 15 minute load averages (empty where /proc/loadavg is missing): the figures depend on them.
std::vector<double> LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> load(3);
  if (!(in >> load[0] >> load[1] >> load[2])) return {};
  return load;
}

}  // namespace

Command BenchCommand() {
  return {"bench", "Time each stage's kernels against plain references (docs/BENCHMARKS.md)",
          [](CLI::App& app) {
            auto stage = std::make_shared<std::string>();
            auto json = std::make_shared<bool>(false);
            auto options = std::make_shared<bench::BenchOptions>();
            std::string names = "all";
            for (const bench::BenchStage& s : bench::BenchStages()) names += "|" + s.name;
            app.add_option("STAGE", *stage, "Stage to benchmark: " + names)->required();
            app.add_flag("--json", *json, "Machine-readable output");
            app.add_flag("--quick", options->quick,
                         "Smoke run: small sizes, one repetition (seconds; figures not meaningful)");
            app.add_option("--frames", options->frames,
                           "Motion length for the similarity kernels (default 2000, 200 with --quick)")
                ->check(CLI::Range(40, 100000));
            app.add_flag("--long", options->long_takes,
                         "similarity: also two 72,000-frame walks (exact path in 2 GiB, multiscale; ~1 min)");
            return [stage, json, options]() {
              nlohmann::json out = nlohmann::json::object();
              const std::vector<double> load = LoadAverage();
              out["machine"] = {{"load_average", load},
                                {"hardware_threads", std::thread::hardware_concurrency()}};
              if (!*json && load.size() == 3) {
                std::printf("load average %.2f %.2f %.2f on %u hardware threads\n", load[0], load[1], load[2],
                            std::thread::hardware_concurrency());
              }
              bool found = false;
              for (const bench::BenchStage& s : bench::BenchStages()) {
                if (*stage != "all" && *stage != s.name) continue;
                found = true;
                const std::vector<bench::BenchFigure> figures = s.run(*options);
                if (*json) {
                  nlohmann::json list = nlohmann::json::array();
                  for (const bench::BenchFigure& f : figures) list.push_back(ToJson(f));
                  out[s.name] = list;
                } else {
                  PrintTable(s.name, figures);
                }
              }
              if (!found) throw UsageError("unknown bench stage '" + *stage + "'");
              if (*json) std::cout << out.dump(2) << "\n";
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
