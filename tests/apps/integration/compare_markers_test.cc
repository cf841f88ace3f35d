// mocap compare on marker files: d^p needs no skeleton, so two labelled marker takes are compared on the markers
// they share. On warped-walk's truth markers (B is A time-warped, rotated 30 deg about the vertical and moved),
// the path recovers the known warp, scored by mocap validate against pairs/walk_a__walk_b/warp.csv.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/json_util.h"
#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::RunMocap;

// The bound: within one frame of the true warp on average.
constexpr double kMaxMarkerMeanFrameError = 1.0;

TEST(CompareMarkers, WarpedWalkMarkerTakesRecoverTheKnownWarp) {
  const fs::path session = testing::ScratchDir("session"), results = testing::ScratchDir("results");
  std::string output;
  ASSERT_EQ(RunMocap(results, "simulate --scenario warped-walk --out '" + session.string() + "'", &output),
            0);
  const fs::path out = results / "compare" / "walk_a__walk_b_points";
  const std::string a = (session / "takes/walk_a/truth/markers.c3d").string();
  const std::string b = (session / "takes/walk_b/truth/markers.c3d").string();
  ASSERT_EQ(RunMocap(results, "compare '" + a + "' '" + b + "' --cost points --out '" + out.string() + "'",
                     &output),
            0);
  const nlohmann::json report = ReadJsonFile((out / "report.json").string());
  EXPECT_EQ(report["a_kind"], "markers");
  EXPECT_EQ(report["markers"].size(), 40u);  // The full-body marker set, all shared.
  // d^q compares joint rotations, which marker takes do not have.
  EXPECT_EQ(RunMocap(results, "compare '" + a + "' '" + b + "' --out '" + (results / "quat").string() + "'",
                     &output),
            2);
  fs::create_directories(results /
                         "takes");  // No take was reconstructed: validate scores the comparison only.
  ASSERT_EQ(
      RunMocap(results, "validate --truth '" + session.string() + "' --results '" + results.string() + "'",
               &output),
      0);
  const nlohmann::json v = ReadJsonFile((results / "validation.json").string());
  const nlohmann::json& points = v["comparison"]["walk_a__walk_b"]["points"];
  ASSERT_TRUE(points.contains("mean_frame_error")) << v.dump(2);
  EXPECT_LE(points["mean_frame_error"].get<double>(), kMaxMarkerMeanFrameError) << points.dump(2);
}

}  // namespace
}  // namespace mocap
