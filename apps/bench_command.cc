// mocap bench <stage>|all [--json]: each stage's kernels timed in one process against plain references,
// printed as a table (or JSON). Stages register in bench/bench_registry.cc.
#include <cstdio>
#include <iostream>
#include <memory>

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
  }
}

nlohmann::json ToJson(const bench::BenchFigure& f) {
  nlohmann::json j = {{"name", f.name}, {"seconds", f.seconds},   {"work", f.work},
                      {"unit", f.unit}, {"rate_per_s", f.Rate()}, {"note", f.note}};
  if (!f.reference.empty()) {
    j["reference"] = f.reference;
    j["reference_seconds"] = f.reference_seconds;
    j["ratio"] = f.Ratio();
  }
  return j;
}

}  // namespace

Command BenchCommand() {
  return {"bench", "Time each stage's kernels against plain references (docs/BENCHMARKS.md)",
          [](CLI::App& app) {
            auto stage = std::make_shared<std::string>();
            auto json = std::make_shared<bool>(false);
            std::string names = "all";
            for (const bench::BenchStage& s : bench::BenchStages()) names += "|" + s.name;
            app.add_option("STAGE", *stage, "Stage to benchmark: " + names)->required();
            app.add_flag("--json", *json, "Machine-readable output");
            return [stage, json]() {
              nlohmann::json out = nlohmann::json::object();
              bool found = false;
              for (const bench::BenchStage& s : bench::BenchStages()) {
                if (*stage != "all" && *stage != s.name) continue;
                found = true;
                const std::vector<bench::BenchFigure> figures = s.run();
                if (*json) {
                  nlohmann::json list = nlohmann::json::array();
                  for (const bench::BenchFigure& f : figures) list.push_back(ToJson(f));
                  out[s.name] = list;
                } else {
                  PrintTable(s.name, figures);
                }
              }
              if (!found) throw std::invalid_argument("unknown bench stage '" + *stage + "'");
              if (*json) std::cout << out.dump(2) << "\n";
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
