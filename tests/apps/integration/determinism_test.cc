// The same inputs give byte-identical outputs with one thread and with two (core/parallel.h), for every stage
// of the chain: the simulator's session, then the pipeline on it (calibration, reconstruction and labelling,
// subject calibration, IK, comparisons, self-similarity, validation). Timings aside: in report.json files the
// keys that hold seconds are left out of the comparison, and the logs and the human-readable reports (which
// print the times) are only required to exist in both.
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/json_util.h"
#include "tests/apps/run_mocap.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

// Runs `MOCAP_THREADS=threads mocap ARGS` in `cwd`; the console goes to cwd/console-<threads>.log.
int RunWithThreads(const fs::path& cwd, int threads, const std::string& args) {
  const std::string command = "cd '" + cwd.string() + "' && MOCAP_THREADS=" + std::to_string(threads) + " " +
                              std::string(MOCAP_BINARY_DIR) + "/bin/mocap " + args + " > console-" +
                              std::to_string(threads) + ".log 2>&1";
  return std::system(command.c_str());
}

// The keys whose values are wall times, and the pipeline's own thread count (which is what differs).
bool IsTimingKey(const std::string& key) {
  return key == "elapsed_s" || key == "seconds" || key == "wall_seconds" || key == "time_s" ||
         key.rfind("timings", 0) == 0 || key == "threads";
}

nlohmann::json WithoutTimings(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!IsTimingKey(it.key())) out[it.key()] = WithoutTimings(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& e : j) out.push_back(WithoutTimings(e));
    return out;
  }
  return j;
}

std::set<std::string> FilesUnder(const fs::path& root) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files.insert(fs::relative(e.path(), root).string());
  }
  return files;
}

// Every file of `one` is in `two` and the other way round, with the same bytes (timings aside). Returns the
// number of files compared byte for byte or as JSON.
int ExpectSameTrees(const fs::path& one, const fs::path& two) {
  const std::set<std::string> files_one = FilesUnder(one), files_two = FilesUnder(two);
  EXPECT_EQ(files_one, files_two) << one << " and " << two << " hold different files";
  int compared = 0;
  for (const std::string& f : files_one) {
    if (!files_two.count(f)) continue;
    const std::string ext = fs::path(f).extension().string();
    if (ext == ".log" || ext == ".md" || ext == ".html") continue;
    ++compared;
    if (ext == ".json") {
      EXPECT_EQ(WithoutTimings(ReadJsonFile((one / f).string())).dump(1),
                WithoutTimings(ReadJsonFile((two / f).string())).dump(1))
          << f << " differs between one thread and two";
    } else {
      EXPECT_TRUE(testing::ReadFile(one / f) == testing::ReadFile(two / f))
          << f << " differs between one thread and two";
    }
  }
  return compared;
}

TEST(Determinism, OneThreadAndTwoGiveTheSameOutputsAtEveryStage) {
  const fs::path dir = fs::path(MOCAP_BINARY_DIR) / "test-scratch" / "determinism";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(MOCAP_SOURCE_DIR) / "tools" / "small_session_scenario.json", dir / "scenario.json");
  // Each run writes to the same folder names (paths inside the outputs then agree); the first is moved aside.
  for (int threads : {1, 2}) {
    ASSERT_EQ(RunWithThreads(dir, threads, "simulate --scenario scenario.json --out session"), 0)
        << "see " << (dir / ("console-" + std::to_string(threads) + ".log"));
    ASSERT_EQ(RunWithThreads(dir, threads,
                             "pipeline --session session --out out --threads " + std::to_string(threads)),
              0)
        << "see " << (dir / ("console-" + std::to_string(threads) + ".log"));
    if (threads == 1) {
      fs::rename(dir / "session", dir / "session-1");
      fs::rename(dir / "out", dir / "out-1");
    }
  }
  // The session has the rig, the wand, L-frame and four takes with their truth; the pipeline's outputs are
  // every stage's files: at least one per stage and take.
  constexpr int kMinSessionFiles = 20, kMinPipelineFiles = 40;
  EXPECT_GE(ExpectSameTrees(dir / "session-1", dir / "session"), kMinSessionFiles);
  EXPECT_GE(ExpectSameTrees(dir / "out-1", dir / "out"), kMinPipelineFiles);
}

}  // namespace
}  // namespace mocap
