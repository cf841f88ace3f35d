// mocap demo: the main job on the built-in default scenario, `mocap pipeline --scenario walk-two-speeds --out
// OUT` (apps/pipeline_command.cc): simulate a session, calibrate the cameras from the wand and the L-frame,
// reconstruct and label every take, calibrate the subject, solve inverse kinematics, and compare the walks
// (d^q and d^p cost matrices with their DTW paths, self-similarity of each).
#include <memory>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/run_command.h"

namespace mocap::apps {

Command DemoCommand() {
  return {"demo", "The main job on the built-in default scenario: mocap pipeline --scenario walk-two-speeds",
          [](CLI::App& app) {
            auto out = std::make_shared<std::string>("out/demo");
            auto seed = std::make_shared<int>(1);
            app.add_option("--out", *out, "Output folder")->capture_default_str();
            app.add_option("--seed", *seed, "Seed of the simulated capture")->capture_default_str();
            return [out, seed]() {
              return RunCommand({"pipeline", "--scenario", "walk-two-speeds", "--seed", std::to_string(*seed),
                                 "--out", *out});
            };
          }};
}

}  // namespace mocap::apps
