// `mocap calibrate --charuco` on rendered views of a ChArUco board (tests/calib/charuco_rendering.h): the
// camera's intrinsics from the images, the detection in report.json, and the usage errors.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_mocap.h"
#include "tests/calib/charuco_rendering.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunMocap;
namespace fs = std::filesystem;

TEST(CalibrateCharucoCommand, CalibratesACameraFromBoardImages) {
  const fs::path dir = testing::ScratchDir("calibrate_charuco");
  fs::create_directories(dir / "cam1");
  testing::RenderViews(dir / "cam1", 16);
  std::string out;
  ASSERT_EQ(RunMocap(dir,
                     "calibrate --charuco 5x7 --square 0.04 --marker 0.03 --dictionary DICT_4X4_50 --images "
                     "'cam1/view*.png' --fix-k3 --no-figures --out calib",
                     &out),
            0)
      << out;
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir / "calib/report.json"));
  EXPECT_EQ(report["detection"]["found"][0], 16) << report.dump();
  const nlohmann::json rig = nlohmann::json::parse(ReadFile(dir / "calib/rig.json"));
  const Camera truth = testing::TrueCamera();
  // The library's test (calib/charuco_detection_test.cc) measured 0.03-0.10% over four scenes.
  EXPECT_NEAR(rig["cameras"][0]["fx_px"].get<double>() / truth.fx_px(), 1, 2e-3);
  EXPECT_NEAR(rig["cameras"][0]["fy_px"].get<double>() / truth.fy_px(), 1, 2e-3);
  EXPECT_TRUE(fs::exists(dir / "calib/observations.csv"));

  EXPECT_EQ(RunMocap(dir,
                     "calibrate --charuco 5x7 --square 0.04 --marker 0.03 --dictionary DICT_9X9_1 --images "
                     "'cam1/view*.png' --out bad",
                     &out),
            2);
  EXPECT_THAT(out, HasSubstr("unknown ArUco dictionary 'DICT_9X9_1'"));
  EXPECT_EQ(
      RunMocap(dir, "calibrate --charuco 5x7 --square 0.04 --marker 0.05 --images 'cam1/view*.png' --out bad",
               &out),
      2);
  EXPECT_THAT(out, HasSubstr("--marker: give the marker size in metres, under the square's"));
  EXPECT_EQ(RunMocap(dir,
                     "calibrate --charuco 5x7 --chessboard 9x6 --square 0.04 --marker 0.03 --images "
                     "'cam1/view*.png' --out bad",
                     &out),
            2);
  EXPECT_THAT(out, HasSubstr("give exactly one of --wand, --targets, --chessboard and --charuco"));
  EXPECT_EQ(
      RunMocap(dir,
               "calibrate --chessboard 9x6 --square 0.04 --marker 0.03 --images 'cam1/view*.png' --out bad",
               &out),
      2);
  EXPECT_THAT(out, HasSubstr("--marker and --dictionary: only with --charuco"));
}

}  // namespace
}  // namespace mocap
