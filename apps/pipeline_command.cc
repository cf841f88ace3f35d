// mocap pipeline (--scenario NAME [--seed N] | --session DIR) --out OUT [--model MODEL]: the whole chain from
// raw camera data to compared motions, through the stage commands a user would type (apps/run_command.h), so
// that every stage's outputs are in the guide's file contracts and each can be re-run by hand:
//   0. --scenario: mocap simulate --scenario NAME --out OUT/session; then as --session OUT/session
//   1. calibration: DIR/rig.json when the session has one, else mocap calibrate --wand DIR/calibration/wand
//      [--lframe DIR/calibration/lframe] --out OUT/calibration
//   2. every take DIR/takes/<take> (a folder with obs.csv): mocap reconstruct --model MODEL --static
//      DIR/takes/<static> --out OUT/takes/<take>/reconstruct
//   3. mocap calibrate-subject on the static's (and the range of motion's) markers --out OUT/subject
//   4. every take but the static: mocap ik --model OUT/subject/subject.json --out OUT/takes/<take>/ik
//   5. every pair of motion takes (not the static, not the range of motion): mocap compare a b --cost quat
//      and --cost points --out OUT/compare/<a>__<b>_<cost>; every motion take: mocap selfsim
// A stage that fails is recorded (stage, take, message) and the stages and takes that do not need it go on;
// the exit code is then 1. OUT/report.json lists every stage's command line, exit code, message and time, and
// the console ends with the same as a table.
//   6. a simulated session (with truth/): mocap validate --truth DIR --results OUT (OUT/validation.json)
// Not yet (the pipeline issue): the HTML report, takes in parallel, validation of comparisons against warps.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/exit_status.h"
#include "apps/run_command.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/io/json_util.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct PipelineOptions {
  std::string scenario, session, output, model;
  std::string static_take = "static", rom_take = "rom";
  int seed = 1;
};

struct StageRun {
  std::string stage, take, command;
  int code = 0;
  std::string message;
  double seconds = 0;
};

class Pipeline {
 public:
  // Runs one stage; true when it succeeded.
  bool Run(const std::string& stage, const std::string& take, const std::vector<std::string>& args) {
    StageRun run{stage, take, CommandLine(args), 0, "", 0};
    const auto start = std::chrono::steady_clock::now();
    try {
      run.code = RunCommand(args);
      if (run.code != kExitSuccess) run.message = "exit " + std::to_string(run.code);
    } catch (...) {
      const ExitStatus status = ExitStatusFor(std::current_exception());
      run.code = status.code;
      run.message = status.message;
      std::cerr << "mocap pipeline: " << stage << (take.empty() ? "" : " " + take) << ": " << status.message
                << "\n";
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runs_.push_back(run);
    return run.code == kExitSuccess;
  }
  void Skip(const std::string& stage, const std::string& take, const std::string& why) {
    runs_.push_back({stage, take, "", kExitFailure, "not run: " + why, 0});
  }
  const std::vector<StageRun>& runs() const { return runs_; }

 private:
  std::vector<StageRun> runs_;
};

int RunPipeline(const PipelineOptions& o) {
  if (o.scenario.empty() == o.session.empty())
    throw UsageError("give exactly one of --scenario and --session");
  const fs::path out(o.output);
  fs::create_directories(out);
  const std::string model = o.model.empty() ? (DataDir() / "models" / "fullbody.json").string() : o.model;
  Pipeline p;
  fs::path session = o.session;
  if (!o.scenario.empty()) {
    session = out / "session";
    if (!p.Run("simulate", "",
               {"simulate", "--scenario", o.scenario, "--seed", std::to_string(o.seed), "--out",
                session.string()}))
      return kExitFailure;
  }
  if (!fs::is_directory(session / "takes"))
    throw Error(session.string(), "", "no takes/ folder in the session");

  // 1. Calibration.
  fs::path rig = session / "rig.json";
  if (!fs::exists(rig)) {
    std::vector<std::string> args = {"calibrate", "--wand", (session / "calibration" / "wand").string()};
    if (fs::exists(session / "calibration" / "lframe" / "obs.csv"))
      args.insert(args.end(), {"--lframe", (session / "calibration" / "lframe").string()});
    args.insert(args.end(), {"--out", (out / "calibration").string()});
    rig = out / "calibration" / "rig.json";
    if (!fs::exists(session / "calibration" / "wand" / "obs.csv")) {
      p.Skip("calibrate", "", "the session has neither rig.json nor calibration/wand");
    } else {
      p.Run("calibrate", "", args);
    }
  }
  std::vector<std::string> takes;
  for (const fs::directory_entry& e : fs::directory_iterator(session / "takes"))
    if (fs::exists(e.path() / "obs.csv")) takes.push_back(e.path().filename().string());
  std::sort(takes.begin(), takes.end());
  const bool has_static = std::find(takes.begin(), takes.end(), o.static_take) != takes.end();
  const bool has_rom = std::find(takes.begin(), takes.end(), o.rom_take) != takes.end();

  // 2. Reconstruction and labelling.
  std::set<std::string> reconstructed;
  auto markers_of = [&](const std::string& take) {
    return (out / "takes" / take / "reconstruct" / "markers.c3d").string();
  };
  for (const std::string& take : takes) {
    if (!fs::exists(rig)) {
      p.Skip("reconstruct", take, "no rig");
    } else if (!has_static) {
      p.Skip("reconstruct", take, "no static take '" + o.static_take + "' to label with");
    } else if (p.Run("reconstruct", take,
                     {"reconstruct", "--rig", rig.string(), "--obs", (session / "takes" / take).string(),
                      "--model", model, "--static", (session / "takes" / o.static_take).string(), "--out",
                      (out / "takes" / take / "reconstruct").string()})) {
      reconstructed.insert(take);
    }
  }
  // 3. Subject calibration.
  const std::string subject = (out / "subject" / "subject.json").string();
  bool have_subject = false;
  if (reconstructed.count(o.static_take)) {
    std::vector<std::string> args = {"calibrate-subject", "--model", model, "--static",
                                     markers_of(o.static_take)};
    if (has_rom && reconstructed.count(o.rom_take))
      args.insert(args.end(), {"--rom", markers_of(o.rom_take)});
    args.insert(args.end(), {"--out", (out / "subject").string()});
    have_subject = p.Run("calibrate-subject", o.static_take, args);
  } else {
    p.Skip("calibrate-subject", o.static_take, "the static take was not reconstructed");
  }
  // 4. Inverse kinematics.
  std::vector<std::string> motions;  // Takes with a motion to compare.
  for (const std::string& take : takes) {
    if (take == o.static_take) continue;
    if (!have_subject || !reconstructed.count(take)) {
      p.Skip("ik", take, !have_subject ? "no subject model" : "the take was not reconstructed");
      continue;
    }
    if (p.Run("ik", take,
              {"ik", "--model", subject, "--markers", markers_of(take), "--out",
               (out / "takes" / take / "ik").string()}) &&
        take != o.rom_take)
      motions.push_back(take);
  }
  // 5. Comparisons and self-similarity.
  auto bvh_of = [&](const std::string& take) {
    return (out / "takes" / take / "ik" / "motion.bvh").string();
  };
  for (std::size_t a = 0; a < motions.size(); ++a) {
    for (std::size_t b = a + 1; b < motions.size(); ++b) {
      for (const std::string cost : {"quat", "points"}) {
        p.Run("compare " + cost, motions[a] + "__" + motions[b],
              {"compare", bvh_of(motions[a]), bvh_of(motions[b]), "--cost", cost, "--out",
               (out / "compare" / (motions[a] + "__" + motions[b] + "_" + cost)).string()});
      }
    }
    p.Run("selfsim", motions[a],
          {"selfsim", bvh_of(motions[a]), "--out", (out / "takes" / motions[a] / "selfsim").string()});
  }

  // 6. Validation against the truth of a simulated session.
  if (fs::is_directory(session / "truth"))
    p.Run("validate", "", {"validate", "--truth", session.string(), "--results", out.string()});

  // Report and summary.
  nlohmann::json stages = nlohmann::json::array();
  int failures = 0;
  std::printf("\n%-18s %-28s %6s %9s  %s\n", "stage", "take", "exit", "time [s]", "message");
  for (const StageRun& r : p.runs()) {
    stages.push_back({{"stage", r.stage},
                      {"take", r.take},
                      {"command", r.command},
                      {"exit_code", r.code},
                      {"message", r.message},
                      {"seconds", r.seconds}});
    failures += r.code != kExitSuccess;
    std::printf("%-18s %-28s %6d %9.2f  %s\n", r.stage.c_str(), r.take.c_str(), r.code, r.seconds,
                r.message.c_str());
  }
  nlohmann::json report = {{"stage", "pipeline"},
                           {"session", session.string()},
                           {"model", model},
                           {"stages", stages},
                           {"num_failures", failures}};
  WriteJsonFile((out / "report.json").string(), report);
  // 7. mocap report (OUT/report.html, report.md) reads report.json: it runs last and is added to it after.
  if (!p.Run("report", "", {"report", "--results", out.string()})) ++failures;
  const StageRun& r = p.runs().back();
  report["stages"].push_back({{"stage", r.stage},
                              {"take", r.take},
                              {"command", r.command},
                              {"exit_code", r.code},
                              {"message", r.message},
                              {"seconds", r.seconds}});
  report["num_failures"] = failures;
  WriteJsonFile((out / "report.json").string(), report);
  std::printf("%-18s %-28s %6d %9.2f  %s\n", r.stage.c_str(), "", r.code, r.seconds, r.message.c_str());
  std::cout << "\npipeline: " << p.runs().size() << " stages, " << failures << " failed; outputs in "
            << out.string() << "\n";
  return failures ? kExitFailure : kExitSuccess;
}

}  // namespace

Command PipelineCommand() {
  return {
      "pipeline",
      "Raw camera data to compared motions: calibrate, reconstruct, calibrate the subject, IK, compare",
      [](CLI::App& app) {
        auto o = std::make_shared<PipelineOptions>();
        app.add_option("--scenario", o->scenario, "Simulate this scenario first (e.g. walk-two-speeds)");
        app.add_option("--seed", o->seed, "Seed of the simulated session")->capture_default_str();
        app.add_option("--session", o->session, "Session folder laid out as mocap simulate writes it");
        app.add_option("--model", o->model, "Model whose markers name the trajectories (default fullbody)");
        app.add_option("--static-take", o->static_take, "Name of the static take")->capture_default_str();
        app.add_option("--rom-take", o->rom_take, "Name of the range-of-motion take")->capture_default_str();
        app.add_option("--out", o->output, "Output folder")->required();
        return [o]() { return RunPipeline(*o); };
      }};
}

}  // namespace mocap::apps
