// End-to-end test of `mocap bench core`: the built binary's quick run and its JSON keys.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ReadFile;
using testing::RunMocap;

namespace fs = std::filesystem;

// The observation layout is the memory budget: 32 bytes (core/observation.h) plus the frame offsets
// (8 bytes per 2000 observations) and the camera names (under 0.01 byte per observation at 100 000).
TEST(BenchCore, QuickRunReportsBytesPerObservationWithinBudget) {
  constexpr double kMaxBytesPerObservation = 32.1;
  std::string output;
  ASSERT_EQ(RunMocap("bench core --json --quick", &output), 0) << output;
  const nlohmann::json bench = nlohmann::json::parse(output);
  ASSERT_TRUE(bench.contains("core")) << output;
  int with_bytes = 0;
  bool read_identical = false;
  for (const nlohmann::json& f : bench["core"]) {
    for (const char* key : {"name", "seconds", "work", "unit", "rate_per_s", "note"})
      EXPECT_TRUE(f.contains(key)) << key << " missing in " << f.dump();
    if (f.contains("bytes_per_observation")) {
      ++with_bytes;
      EXPECT_GE(f["bytes_per_observation"].get<double>(), 32.0) << f.dump();
      EXPECT_LE(f["bytes_per_observation"].get<double>(), kMaxBytesPerObservation) << f.dump();
    }
    if (f["name"] == "obs.csv read (ReadTake)") {
      EXPECT_GT(f["ratio"].get<double>(), 0) << f.dump();
      read_identical = f["note"].get<std::string>().find("read back identical: yes") != std::string::npos;
    }
  }
  EXPECT_EQ(with_bytes, 2);
  EXPECT_TRUE(read_identical);
}

}  // namespace
}  // namespace mocap
