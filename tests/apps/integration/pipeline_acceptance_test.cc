// The pipeline issue's acceptance on simulated sessions, through the built binary: the DTW path between
// warped-walk's takes, computed from reconstructed and IK-solved motions, against the known warp; and the
// shape of the default scenario's fast-against-slow path. Each runs a whole pipeline (tens of seconds).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/json_util.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

// Runs `mocap pipeline --scenario NAME --out <scratch>/NAME` and returns its validation.json.
nlohmann::json RunScenario(const std::string& name) {
  const fs::path out = fs::path(MOCAP_BINARY_DIR) / "test-scratch" / "pipeline-acceptance" / name;
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string command = std::string(MOCAP_BINARY_DIR) + "/bin/mocap pipeline --scenario " + name +
                              " --out '" + out.string() + "' > '" + (out / "console.log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command << " failed: see " << (out / "console.log").string();
  if (!fs::exists(out / "validation.json")) return nlohmann::json::object();
  return ReadJsonFile((out / "validation.json").string());
}

// The bound: the path's A frame at every B frame within one frame of the true warp on average.
constexpr double kMaxMeanFrameError = 1.0;

TEST(PipelineAcceptance, WarpedWalkPathMatchesTheKnownWarpWithinOneFrame) {
  const nlohmann::json v = RunScenario("warped-walk");
  ASSERT_TRUE(v.contains("comparison")) << v.dump(2);
  const nlohmann::json& pair = v["comparison"]["walk_a__walk_b"];
  for (const char* cost : {"quat", "points"}) {
    SCOPED_TRACE(cost);
    ASSERT_TRUE(pair.contains(cost)) << pair.dump(2);
    ASSERT_TRUE(pair[cost].contains("mean_frame_error")) << pair[cost].dump(2);
    EXPECT_LE(pair[cost]["mean_frame_error"].get<double>(), kMaxMeanFrameError) << pair[cost].dump(2);
  }
}

// walk_slow covers the same five steps as walk_fast in more frames, so the path (A = walk_fast on the
// vertical axis, B = walk_slow on the horizontal) advances more frames of B than of A: slope above 1 and
// more horizontal than vertical steps.
TEST(PipelineAcceptance, FastAgainstSlowWalkPathIsMoreHorizontalThanVertical) {
  const nlohmann::json v = RunScenario("walk-two-speeds");
  ASSERT_TRUE(v.contains("comparison")) << v.dump(2);
  const nlohmann::json& pair = v["comparison"]["walk_fast__walk_slow"];
  for (const char* cost : {"quat", "points"}) {
    SCOPED_TRACE(cost);
    ASSERT_TRUE(pair.contains(cost)) << pair.dump(2);
    EXPECT_GT(pair[cost]["path_slope"].get<double>(), 1.0);
    EXPECT_GT(pair[cost]["horizontal_steps"].get<long long>(), pair[cost]["vertical_steps"].get<long long>());
  }
  // The calibration's validation: the rig's shape, after the best rigid alignment with the truth, within what
  // the calibration's covariance predicts (1.5 times its 95th percentile: past the 99.9th, as in
  // wand_calibration_integration_test.cc).
  ASSERT_TRUE(v.contains("calibration")) << v.dump(2);
  const nlohmann::json& c = v["calibration"];
  ASSERT_TRUE(c.contains("max_shape_centre_error_m")) << c.dump(2);
  ASSERT_TRUE(c.contains("predicted_shape_centre_error_p95_m")) << c.dump(2);
  EXPECT_GT(c["predicted_shape_centre_error_median_m"].get<double>(), 0) << c.dump(2);
  EXPECT_LT(c["max_shape_centre_error_m"].get<double>(),
            1.5 * c["predicted_shape_centre_error_p95_m"].get<double>())
      << c.dump(2);
}

}  // namespace
}  // namespace mocap
