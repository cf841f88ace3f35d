// mocap simulate --scenario NAME|FILE.json [--seed N] [--cameras N] [--noise-px S] [--ghost-rate R]
//                [--images] [--list] --out DIR: a synthetic capture with ground truth (the output layout
//                is in sim/session_writer.h).
#include <filesystem>
#include <iostream>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "apps/command.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/summary_json.h"
#include "sim/scenario.h"
#include "sim/session.h"
#include "sim/session_writer.h"

namespace mocap::apps {

namespace {

struct SimulateArgs {
  std::string scenario = "walk-two-speeds";
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<int> cameras;
  std::optional<double> noise_px, ghost_rate;
  bool images = false, list = false;
};

void WritePng(const std::string& path, const Image8& image) {
  const cv::Mat mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  // Encode in memory, then write atomically like every other output.
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", mat, bytes)) throw Error(path, "", "PNG encoding failed");
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

int Run(const SimulateArgs& args) {
  if (args.list) {
    for (const std::string& name : sim::BuiltinScenarioNames()) {
      std::cout << name << (name == "walk-two-speeds" ? " (default)" : "") << ": "
                << sim::BuiltinScenarioSummary(name) << "\n";
    }
    return kExitSuccess;
  }
  if (args.out.empty()) throw UsageError("--out DIR is required");
  try {
    sim::Scenario scenario = sim::LoadScenario(args.scenario);
    if (args.seed) scenario.seed = *args.seed;
    if (args.cameras) scenario.rig.num_cameras = *args.cameras;
    if (args.noise_px) scenario.observation.noise_px = *args.noise_px;
    if (args.ghost_rate) scenario.observation.ghost_rate = *args.ghost_rate;
    if (args.images) scenario.images.enabled = true;
    const sim::SimulatedSession session = sim::SimulateSession(scenario);
    sim::SessionWriteOptions options;
    options.write_image = WritePng;
    sim::WriteSession(session, args.out, options);
    std::cout << session.summary.BriefReport();
  } catch (const std::exception& e) {
    // Record the failure in DIR/report.json as well, then let main() report it and set the exit code. When
    // DIR itself cannot be written, the original error is still the one reported.
    try {
      StageSummary failed;
      failed.message = e.what();
      nlohmann::json report = StageSummaryToJson(failed);
      report["command"] = "simulate";
      report["scenario"] = args.scenario;
      report["errors"] = {e.what()};
      WriteJsonFile((std::filesystem::path(args.out) / "report.json").string(), report);
    } catch (const std::exception&) {
    }
    throw;
  }
  return kExitSuccess;
}

}  // namespace

Command SimulateCommand() {
  return {"simulate", "Simulate a capture session (rig, subject, takes) with ground truth",
          [](CLI::App& app) {
            auto args = std::make_shared<SimulateArgs>();
            app.add_option("--scenario", args->scenario, "Built-in scenario name or scenario JSON file")
                ->capture_default_str();
            app.add_option("--out", args->out, "Output folder");
            app.add_option("--seed", args->seed, "Seed of every random stream (overrides the scenario's)");
            app.add_option("--cameras", args->cameras, "Number of cameras (overrides the scenario's)")
                ->check(CLI::Range(1, 256));
            app.add_option("--noise-px", args->noise_px, "Blob centroid noise sigma, pixels")
                ->check(CLI::NonNegativeNumber);
            app.add_option("--ghost-rate", args->ghost_rate, "Random ghost blobs per camera and frame")
                ->check(CLI::NonNegativeNumber);
            app.add_flag("--images", args->images, "Also render 8-bit PNG frames per camera");
            app.add_flag("--list", args->list, "List the built-in scenarios and exit");
            return [args]() { return Run(*args); };
          }};
}

}  // namespace mocap::apps
