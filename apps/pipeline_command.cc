// mocap pipeline (--scenario NAME [--seed N] | --session DIR) --out OUT [--model MODEL] [--threads N]: the
// whole chain from raw camera data to compared motions, through the stage commands a user would type
// (apps/run_command.h), so that every stage's outputs are in the guide's file contracts and each can be re-run
// by hand:
//   0. --scenario: mocap simulate --scenario NAME --out OUT/session; then as --session OUT/session
//   1. calibration: DIR/rig.json when the session has one, else mocap calibrate --wand DIR/calibration/wand
//      [--lframe DIR/calibration/lframe] --out OUT/calibration
//   2. every take DIR/takes/<take> (a folder with obs.csv): mocap reconstruct --model MODEL --static
//      DIR/takes/<static> --out OUT/takes/<take>/reconstruct
//   3. mocap calibrate-subject on the static's (and the range of motion's) markers --out OUT/subject
//   4. every take but the static: mocap ik --model OUT/subject/subject.json --out OUT/takes/<take>/ik
//   5. every pair of motion takes (not the static, not the range of motion): mocap compare a b --cost quat
//      and --cost points --out OUT/compare/<a>__<b>_<cost>; every motion take: mocap selfsim
//   5b. mocap view OUT --export OUT/viewer.html: the viewer's page of every take and comparison, which the
//      report links to; optional (a page over the size limit is reported, not a failure of the pipeline)
//   6. a simulated session (with truth/): mocap validate --truth DIR --results OUT (OUT/validation.json,
//      comparisons against the session's known warps included)
// Stages 1-5 run as child processes of this binary (one log each, OUT/logs/<stage>[_<take>].log), up to
// --threads at a time (default: all cores), each as soon as the stages it needs are done: the takes'
// reconstructions side by side, the subject calibration once the static (and range of motion) are
// reconstructed, then the takes' IK, then the comparisons. A stage that fails is recorded (stage, take,
// message), named on stderr, and the stages and takes that do not need it go on; the exit code is then 1.
// On a terminal, one line per finished stage and take. OUT/report.json lists every stage in a fixed order
// (not the order they finished) with its command line, exit code, message, log and time, plus the wall
// time of the whole pipeline; the console ends with the same as a table.
// --resume reuses every stage whose report.json holds the hash of its inputs and options now
// (apps/stage_inputs_hash.h), after removing the temporary files of an interrupted run.
//   7. mocap report --results OUT (OUT/report.html and report.md, apps/report.h), last: it reads report.json,
//      and its own row is added to report.json after it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "apps/command.h"
#include "apps/exit_status.h"
#include "apps/report.h"
#include "apps/run_command.h"
#include "apps/stage_inputs_hash.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/io/json_util.h"
#include "core/job_graph.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

struct PipelineOptions {
  std::string scenario, session, output, model;
  std::string static_take = "static", rom_take = "rom";
  int seed = 1;
  int threads = 0;  // 0: all cores.
  bool resume = false;
};

struct StageRun {
  std::string stage, take, command;
  int code = 0;
  std::string message;
  double seconds = 0;
  std::string log;
  bool reused = false;    // --resume: its outputs were up to date, it did not run.
  bool optional = false;  // Its failure is reported but is not the pipeline's.
};

// A stage's entry in report.json.
nlohmann::json StageJson(const StageRun& r) {
  return {{"stage", r.stage},     {"take", r.take},       {"command", r.command},
          {"exit_code", r.code},  {"message", r.message}, {"log", r.log},
          {"seconds", r.seconds}, {"reused", r.reused},   {"optional", r.optional}};
}

// A stage's row of the console's summary table.
void PrintStageRow(const StageRun& r) {
  std::printf("%-18s %-28s %6d %9.2f  %s\n", r.stage.c_str(), r.take.c_str(), r.code, r.seconds,
              r.message.c_str());
}

// The stages of one pipeline run: planned with their dependencies, then run in parallel (RunPlanned), or
// one at a time right away (Run).
class Pipeline {
 public:
  Pipeline(fs::path out, int threads, bool resume)
      : out_(std::move(out)), threads_(threads), resume_(resume) {}

  // Plans a stage that runs once the stages it needs have succeeded (and those it waits for have finished);
  // args is called when it starts. Returns the stage's index for others' dependencies.
  int Plan(const std::string& stage, const std::string& take, std::function<std::vector<std::string>()> args,
           JobDependencies deps = {}) {
    planned_.push_back({stage, take, std::move(args), "", std::move(deps)});
    return static_cast<int>(planned_.size()) - 1;
  }
  int Plan(const std::string& stage, const std::string& take, const std::vector<std::string>& args,
           JobDependencies deps = {}) {
    return Plan(
        stage, take, [args] { return args; }, std::move(deps));
  }
  // Plans a stage that cannot run; it is reported as failed with "not run: why".
  int Skip(const std::string& stage, const std::string& take, const std::string& why) {
    planned_.push_back({stage, take, {}, why, {}});
    return static_cast<int>(planned_.size()) - 1;
  }
  // Whether planned stage i succeeded; valid from a stage that needs or waits for i.
  bool Succeeded(int i) const {
    std::lock_guard lock(mutex_);
    return succeeded_.count(i) > 0;
  }

  // Runs the planned stages and appends them to runs() in the order they were planned.
  void RunPlanned() {
    std::vector<JobDependencies> deps;
    for (const Planned& p : planned_) deps.push_back(p.deps);
    std::vector<std::string> commands(planned_.size());
    const int total = static_cast<int>(planned_.size());
    int finished = 0;
    const std::vector<JobOutcome> outcomes = RunJobGraph(
        deps, threads_,
        [&](int i) {
          const Planned& p = planned_[i];
          if (!p.skip.empty()) return JobOutcome{kExitFailure, "not run: " + p.skip, 0, -1};
          const std::vector<std::string> args = p.args();
          {
            std::lock_guard lock(mutex_);
            commands[i] = CommandLine(args);
          }
          return RunLogged(p.stage, p.take, args, i);
        },
        [&](int i, const JobOutcome& o) {  // Called one at a time.
          ++finished;
          {
            std::lock_guard lock(mutex_);
            if (o.Succeeded()) succeeded_.insert(i);
          }
          const Planned& p = planned_[i];
          if (o.blocked_by < 0 && !o.Succeeded())  // A cause, not a consequence: named on stderr.
            std::cerr << "mocap pipeline: " << Name(p.stage, p.take) << ": " << o.message
                      << (p.skip.empty() ? " (log " + LogPath(p.stage, p.take).string() + ")" : "") << "\n";
          if (::isatty(STDOUT_FILENO)) {
            std::printf("[%*d/%d] %-40s %s\n", total >= 10 ? 2 : 1, finished, total,
                        Name(p.stage, p.take).c_str(),
                        o.Succeeded() ? ("done in " + Seconds(o.seconds)).c_str() : Message(o).c_str());
            std::fflush(stdout);
          }
        });
    for (int i = 0; i < total; ++i) {
      const Planned& p = planned_[i];
      const bool ran = p.skip.empty() && outcomes[i].blocked_by < 0;
      runs_.push_back({p.stage, p.take, commands[i], outcomes[i].code, Message(outcomes[i]),
                       outcomes[i].seconds, ran ? LogPath(p.stage, p.take).string() : "", Reused(i)});
    }
    planned_.clear();
  }

  // Runs one stage now; true when it succeeded.
  bool Run(const std::string& stage, const std::string& take, const std::vector<std::string>& args) {
    const JobOutcome o = RunLogged(stage, take, args);
    if (o.code != kExitSuccess)
      std::cerr << "mocap pipeline: " << Name(stage, take) << ": " << o.message << " (log "
                << LogPath(stage, take).string() << ")\n";
    else if (::isatty(STDOUT_FILENO))
      std::printf("%-48s done in %s\n", Name(stage, take).c_str(), Seconds(o.seconds).c_str());
    bool reused = false;
    {
      std::lock_guard lock(mutex_);
      reused = reused_.erase(-1) > 0;
    }
    runs_.push_back({stage, take, CommandLine(args), o.code, o.message, o.seconds,
                     LogPath(stage, take).string(), reused});
    return o.code == kExitSuccess;
  }
  const std::vector<StageRun>& runs() const { return runs_; }
  void MarkLastOptional() { runs_.back().optional = true; }

 private:
  struct Planned {
    std::string stage, take;
    std::function<std::vector<std::string>()> args;
    std::string skip;
    JobDependencies deps;
  };
  static std::string Name(const std::string& stage, const std::string& take) {
    return take.empty() ? stage : stage + " " + take;
  }
  static std::string Seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", s);
    return text;
  }
  std::string Message(const JobOutcome& o) const {
    if (o.blocked_by < 0) return o.message;
    const Planned& p = planned_[o.blocked_by];
    return "not run: " + Name(p.stage, p.take) + " failed";
  }
  fs::path LogPath(const std::string& stage, const std::string& take) const {
    std::string name = take.empty() ? stage : stage + "_" + take;
    std::replace(name.begin(), name.end(), ' ', '_');
    return out_ / "logs" / (name + ".log");
  }
  // Whether the stage planned as i was reused by --resume.
  bool Reused(int i) const {
    std::lock_guard lock(mutex_);
    return reused_.count(i) > 0;
  }
  // The stage's own report.json (in the folder after --out); empty for stages without --out.
  static fs::path StageReport(const std::vector<std::string>& args) {
    const auto it = std::find(args.begin(), args.end(), "--out");
    return it != args.end() && it + 1 != args.end() ? fs::path(*(it + 1)) / "report.json" : fs::path();
  }
  // Runs the stage, or with --resume reuses its outputs when its report.json holds the hash of the same
  // inputs and options (written after every successful run: apps/stage_inputs_hash.h).
  JobOutcome RunLogged(const std::string& stage, const std::string& take,
                       const std::vector<std::string>& args, int planned = -1) {
    try {
      const fs::path report = StageReport(args);
      const std::string hash = report.empty() ? "" : StageInputsHash(args);
      if (resume_ && !report.empty() && fs::exists(report)) {
        try {
          const nlohmann::json previous = ReadJsonFile(report.string());
          if (previous.value("inputs_hash", "") == hash) {
            std::lock_guard lock(mutex_);
            reused_.insert(planned);
            return {kExitSuccess, "", 0, -1};
          }
        } catch (const Error&) {  // An unreadable report: the stage runs again.
        }
      }
      JobOutcome o = RunCommandProcess(args, LogPath(stage, take).string());
      if (o.Succeeded() && !report.empty() && fs::exists(report)) {
        nlohmann::json done = ReadJsonFile(report.string());
        done["inputs_hash"] = hash;
        WriteJsonFile(report.string(), done);
      }
      return o;
    } catch (...) {
      const ExitStatus status = ExitStatusFor(std::current_exception());
      return {status.code, status.message, 0, -1};
    }
  }

  fs::path out_;
  int threads_;
  bool resume_;
  std::vector<Planned> planned_;
  std::vector<StageRun> runs_;
  mutable std::mutex mutex_;
  std::set<int> succeeded_, reused_;
};

// --resume: the temporary files a killed run left behind (core/io/file_util.h names them PATH.tmp-<pid>).
void RemoveLeftoverTemporaryFiles(const fs::path& out) {
  std::vector<fs::path> leftovers;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(out)) {
    if (e.is_regular_file() && e.path().filename().string().find(".tmp-") != std::string::npos)
      leftovers.push_back(e.path());
  }
  for (const fs::path& f : leftovers) fs::remove(f);
  if (!leftovers.empty())
    std::cerr << "mocap pipeline: removed " << leftovers.size()
              << " temporary file(s) of an interrupted run\n";
}

int RunPipeline(const PipelineOptions& o) {
  if (o.scenario.empty() == o.session.empty())
    throw UsageError("give exactly one of --scenario and --session");
  if (o.threads < 0)
    throw UsageError("--threads: expected 0 (all cores) or more, got " + std::to_string(o.threads));
  const auto start = std::chrono::steady_clock::now();
  const int threads =
      o.threads > 0 ? o.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const fs::path out(o.output);
  fs::create_directories(out);
  if (o.resume) RemoveLeftoverTemporaryFiles(out);
  const std::string model = o.model.empty() ? (DataDir() / "models" / "fullbody.json").string() : o.model;
  Pipeline p(out, threads, o.resume);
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
  int calibrate = -1;
  if (!fs::exists(rig)) {
    std::vector<std::string> args = {"calibrate", "--wand", (session / "calibration" / "wand").string()};
    if (fs::exists(session / "calibration" / "lframe" / "obs.csv"))
      args.insert(args.end(), {"--lframe", (session / "calibration" / "lframe").string()});
    args.insert(args.end(), {"--out", (out / "calibration").string()});
    rig = out / "calibration" / "rig.json";
    if (!fs::exists(session / "calibration" / "wand" / "obs.csv")) {
      calibrate = p.Skip("calibrate", "", "the session has neither rig.json nor calibration/wand");
    } else {
      calibrate = p.Plan("calibrate", "", args);
    }
  }
  std::vector<std::string> takes;
  for (const fs::directory_entry& e : fs::directory_iterator(session / "takes"))
    if (fs::exists(e.path() / "obs.csv")) takes.push_back(e.path().filename().string());
  std::sort(takes.begin(), takes.end());
  const bool has_static = std::find(takes.begin(), takes.end(), o.static_take) != takes.end();
  const bool has_rom = std::find(takes.begin(), takes.end(), o.rom_take) != takes.end();

  // 2. Reconstruction and labelling, every take side by side; the static and the range of motion first, as
  // the subject calibration waits for them.
  std::map<std::string, int> reconstruct;
  auto markers_of = [&](const std::string& take) {
    return (out / "takes" / take / "reconstruct" / "markers.c3d").string();
  };
  std::vector<std::string> order = takes;
  std::stable_partition(order.begin(), order.end(),
                        [&](const std::string& t) { return t == o.static_take || t == o.rom_take; });
  for (const std::string& take : order) {
    if (!has_static) {
      reconstruct[take] = p.Skip("reconstruct", take, "no static take '" + o.static_take + "' to label with");
      continue;
    }
    JobDependencies deps;
    if (calibrate >= 0) deps.needs = {calibrate};
    reconstruct[take] =
        p.Plan("reconstruct", take,
               {"reconstruct", "--rig", rig.string(), "--obs", (session / "takes" / take).string(), "--model",
                model, "--static", (session / "takes" / o.static_take).string(), "--out",
                (out / "takes" / take / "reconstruct").string()},
               deps);
  }
  // 3. Subject calibration, on the range of motion as well when it was reconstructed.
  const std::string subject = (out / "subject" / "subject.json").string();
  int calibrate_subject = -1;
  if (has_static) {
    JobDependencies deps{{reconstruct[o.static_take]}, {}};
    const int rom = has_rom ? reconstruct[o.rom_take] : -1;
    if (rom >= 0) deps.waits_for = {rom};
    calibrate_subject = p.Plan(
        "calibrate-subject", o.static_take,
        [&, rom] {
          std::vector<std::string> args = {"calibrate-subject", "--model", model, "--static",
                                           markers_of(o.static_take)};
          if (rom >= 0 && p.Succeeded(rom)) args.insert(args.end(), {"--rom", markers_of(o.rom_take)});
          args.insert(args.end(), {"--out", (out / "subject").string()});
          return args;
        },
        deps);
  } else {
    calibrate_subject = p.Skip("calibrate-subject", o.static_take, "no static take");
  }
  // 4. Inverse kinematics, every take side by side.
  std::map<std::string, int> ik;
  std::vector<std::string> motions;  // Takes with a motion to compare.
  for (const std::string& take : takes) {
    if (take == o.static_take) continue;
    ik[take] = p.Plan("ik", take,
                      {"ik", "--model", subject, "--markers", markers_of(take), "--out",
                       (out / "takes" / take / "ik").string()},
                      {{calibrate_subject, reconstruct[take]}, {}});
    if (take != o.rom_take) motions.push_back(take);
  }
  // 5. Comparisons and self-similarity, on the joint angles in metres and radians (angles.csv + root.csv on the
  // subject model; motion.bvh is written in centimetres for other tools).
  auto angles_of = [&](const std::string& take) {
    return (out / "takes" / take / "ik" / "angles.csv").string();
  };
  for (std::size_t a = 0; a < motions.size(); ++a) {
    for (std::size_t b = a + 1; b < motions.size(); ++b) {
      for (const std::string cost : {"quat", "points"}) {
        p.Plan("compare " + cost, motions[a] + "__" + motions[b],
               {"compare", angles_of(motions[a]), angles_of(motions[b]), "--model", subject, "--cost", cost,
                "--out", (out / "compare" / (motions[a] + "__" + motions[b] + "_" + cost)).string()},
               {{ik[motions[a]], ik[motions[b]]}, {}});
      }
    }
    p.Plan("selfsim", motions[a],
           {"selfsim", angles_of(motions[a]), "--model", subject, "--out",
            (out / "takes" / motions[a] / "selfsim").string()},
           {{ik[motions[a]]}, {}});
  }
  p.RunPlanned();

  // The viewer's page of every take and comparison (OUT/viewer.html, which the report links to). Optional:
  // over the page's size limit (long takes) it is not written, which is said, and `mocap view OUT` serves
  // the same instead.
  p.Run("view", "", {"view", out.string(), "--export", (out / kResultsViewerPage).string()});
  p.MarkLastOptional();

  // 6. Validation against the truth of a simulated session.
  if (fs::is_directory(session / "truth") &&
      p.Run("validate", "", {"validate", "--truth", session.string(), "--results", out.string()}) &&
      ::isatty(STDOUT_FILENO)) {  // Its tables, without the command line the log starts with.
    std::ifstream log(p.runs().back().log);
    std::string line;
    std::getline(log, line);
    while (std::getline(log, line)) std::cout << line << "\n";
  }

  // Report and summary.
  nlohmann::json stages = nlohmann::json::array();
  int failures = 0;
  std::printf("\n%-18s %-28s %6s %9s  %s\n", "stage", "take", "exit", "time [s]", "message");
  for (const StageRun& r : p.runs()) {
    stages.push_back(StageJson(r));
    failures += r.code != kExitSuccess && !r.optional;
    PrintStageRow(r);
  }
  nlohmann::json report = {
      {"stage", "pipeline"},
      {"session", session.string()},
      {"model", model},
      {"stages", stages},
      {"num_failures", failures},
      {"threads", threads},
      {"wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  WriteJsonFile((out / "report.json").string(), report);
  // 7. mocap report (OUT/report.html, report.md) reads report.json: it runs last and is added to it after.
  if (!p.Run("report", "", {"report", "--results", out.string()})) ++failures;
  report["stages"].push_back(StageJson(p.runs().back()));
  report["num_failures"] = failures;
  WriteJsonFile((out / "report.json").string(), report);
  PrintStageRow(p.runs().back());
  const auto reused =
      std::count_if(p.runs().begin(), p.runs().end(), [](const StageRun& r) { return r.reused; });
  std::cout << "\npipeline: " << p.runs().size() << " stages, " << failures << " failed"
            << (o.resume ? ", " + std::to_string(reused) + " reused" : std::string()) << "; outputs in "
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
        app.add_option("--threads", o->threads, "Stages run side by side (0: all cores)")
            ->capture_default_str();
        app.add_flag("--resume", o->resume,
                     "Skip the stages whose outputs exist and whose inputs and options are unchanged");
        return [o]() { return RunPipeline(*o); };
      }};
}

}  // namespace mocap::apps
