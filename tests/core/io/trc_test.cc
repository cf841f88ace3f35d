#include "core/io/trc.h"

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ExpectFileError;

constexpr char kTrc[] =
    "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "30.00\t30.00\t3\t2\tcm\t30.00\t1\t3\n"
    "Frame#\tTime\tA\t\t\tB\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "\n"
    "5\t0.133\t1\t2\t3\t4\t5\t6\n"
    "6\t0.167\t1.5\t2\t3\t\t\t\n"
    "7\t0.2\t-1\t-2\t-3\n";

TEST(Trc, ReadsRowsByFrameNumber) {
  const TrcFile file = ParseTrc("small.trc", kTrc);
  EXPECT_EQ(file.markers.MarkerNames(), (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(file.markers.NumFrames(), 3);
  EXPECT_DOUBLE_EQ(file.markers.FrameRateHz(), 30);
  EXPECT_EQ(file.first_frame_number, 5);
  EXPECT_EQ(file.units, "cm");
  constexpr double kMaxErrorM = 1e-15;
  EXPECT_LT((file.markers.At(0, 1)->position_in_world - Eigen::Vector3d(0.04, 0.05, 0.06)).norm(),
            kMaxErrorM);
  EXPECT_LT((file.markers.At(1, 0)->position_in_world - Eigen::Vector3d(0.015, 0.02, 0.03)).norm(),
            kMaxErrorM);
  EXPECT_FALSE(file.markers.At(1, 1).has_value());  // Blank fields.
  EXPECT_FALSE(file.markers.At(2, 1).has_value());  // Row ends early.
  EXPECT_TRUE(file.warnings.empty());
}

TEST(Trc, ReadsOpenSimGait2354) {
  MOCAP_TEST_DATA_PATH(walk_path, "ik/opensim-gait2354/subject01_walk1.trc");
  MOCAP_TEST_DATA_PATH(static_path, "ik/opensim-gait2354/subject01_static.trc");
  const TrcFile walk = ReadTrc(walk_path);
  EXPECT_EQ(walk.markers.NumMarkers(), 41);
  EXPECT_EQ(walk.markers.NumFrames(), 151);
  EXPECT_DOUBLE_EQ(walk.markers.FrameRateHz(), 60);
  EXPECT_EQ(walk.units, "mm");
  EXPECT_EQ(walk.markers.NumMissing(), 0);
  EXPECT_TRUE(walk.warnings.empty());
  // R.ASIS in frame 0 (row 1): 617.247620 1055.275020 170.781980 mm.
  constexpr double kMaxErrorM = 1e-12;
  EXPECT_LT(
      (walk.markers.At(0, 0)->position_in_world - Eigen::Vector3d(0.61724762, 1.05527502, 0.17078198)).norm(),
      kMaxErrorM);
  const TrcFile still = ReadTrc(static_path);
  EXPECT_EQ(still.markers.NumMarkers(), 49);
  EXPECT_EQ(still.markers.NumFrames(), 300);
}

TEST(Trc, RoundTripIsExactUpToUnitConversion) {
  MOCAP_TEST_DATA_PATH(path, "ik/opensim-gait2354/subject01_walk1.trc");
  TrcFile walk = ReadTrc(path);
  walk.markers.SetMissing(3, 7);
  const std::string out = (testing::ScratchDir("trc") / "walk.trc").string();
  WriteTrc(out, walk.markers);
  const TrcFile again = ReadTrc(out);
  EXPECT_EQ(again.markers.MarkerNames(), walk.markers.MarkerNames());
  EXPECT_EQ(again.markers.NumFrames(), 151);
  EXPECT_FALSE(again.markers.At(3, 7).has_value());
  // Shortest round-trip printing of value / 0.001, read back and x 0.001: two roundings of ~1e-16 relative.
  constexpr double kMaxErrorM = 1e-15;
  double max_m = 0;
  for (int f = 0; f < 151; ++f) {
    for (int m = 0; m < 41; ++m) {
      if (!walk.markers.At(f, m)) continue;
      max_m = std::max(max_m,
                       (walk.markers.At(f, m)->position_in_world - again.markers.At(f, m)->position_in_world)
                           .cwiseAbs()
                           .maxCoeff());
    }
  }
  EXPECT_LT(max_m, kMaxErrorM);
  EXPECT_TRUE(again.warnings.empty());
}

TEST(Trc, BadInputNamesFileAndLine) {
  const std::string good = kTrc;
  ExpectFileError([] { ParseTrc("empty.trc", ""); }, "empty.trc", "line 1");
  for (const double fraction : {0.02, 0.2, 0.4, 0.6}) {
    const std::string cut = good.substr(0, static_cast<std::size_t>(good.size() * fraction));
    ExpectFileError([&] { ParseTrc("cut.trc", cut); }, "cut.trc", "line");
  }
  // Cut inside the rows: the frames that are there.
  EXPECT_EQ(ParseTrc("cut.trc", good.substr(0, good.find("6\t0.167"))).markers.NumFrames(), 1);
  for (unsigned seed = 0; seed < 5; ++seed) {
    ExpectFileError([&] { ParseTrc("random.trc", testing::RandomBytes(seed, 2000)); }, "random.trc",
                    "line 1");
  }
  const std::string header = good.substr(0, good.find("5\t0.133"));
  ExpectFileError([&] { ParseTrc("g.trc", header + "5\t0\t1\tx\t3\n"); }, "g.trc", "line 7");
  ExpectFileError([&] { ParseTrc("g.trc", header + "five\t0\t1\t2\t3\n"); }, "g.trc", "line 7");
  ExpectFileError([&] { ParseTrc("g.trc", header + "5\t0\t1\t2\t3\n5\t0\t1\t2\t3\n"); }, "g.trc", "line 8");
  ExpectFileError([&] { ParseTrc("g.trc", header + "5\t0\t1\t2\t3\t4\t5\t6\t7\n"); }, "g.trc", "line 7");
  ExpectFileError([&] { ParseTrc("g.trc", header + "5\t0\t1\t2\t3\n2000000000\t0\t1\t2\t3\n"); }, "g.trc",
                  "line 8");
  std::string units = good;
  units.replace(units.find("\tcm\t"), 4, "\tpc\t");
  ExpectFileError([&] { ParseTrc("u.trc", units); }, "u.trc", "line 3");
  std::string absurd = good;
  absurd.replace(absurd.find("\t3\t2\t"), 5, "\t2147483648\t2147483648\t");
  const TrcFile read = ParseTrc("absurd.trc", absurd);  // The counts are only claims: rows and names win.
  EXPECT_EQ(read.markers.NumFrames(), 3);
  EXPECT_EQ(read.markers.NumMarkers(), 2);
  EXPECT_EQ(read.warnings.size(), 2u);
}

}  // namespace
}  // namespace mocap
