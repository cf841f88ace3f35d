#include "core/io/motion_csv.h"

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

Motion TestMotion() {
  Motion motion({"root", "knee"}, 3, 120);
  for (int f = 0; f < 3; ++f) {
    motion.RootPositionInWorld(f) = Eigen::Vector3d(0.1 * f, 0.9, -1.0 / 3);
    motion.LocalRotation(f, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * f, Eigen::Vector3d::UnitY()));
    motion.LocalRotation(f, 1) =
        Eigen::Quaterniond(Eigen::AngleAxisd(-1.1 * f, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  return motion;
}

TEST(MotionCsv, RoundTripIsExact) {
  const Motion motion = TestMotion();
  const std::string dir = testing::ScratchDir("motion").string();
  WriteMotionCsv(dir + "/angles.csv", dir + "/root.csv", motion);
  const Motion again = ReadMotionCsv(dir + "/angles.csv", dir + "/root.csv", motion.JointNames(), 120);
  ASSERT_EQ(again.NumFrames(), 3);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(again.RootPositionInWorld(f), motion.RootPositionInWorld(f));
    for (int j = 0; j < 2; ++j) {
      // Shortest printing reads back the same doubles; normalising a unit quaternion changes it by ~1 ulp.
      EXPECT_LT((again.LocalRotation(f, j).coeffs() - motion.LocalRotation(f, j).coeffs()).norm(), 1e-15);
    }
  }
  const std::string header = "frame,joint,qw,qx,qy,qz\n";
  EXPECT_EQ(ReadFileToString(dir + "/angles.csv").substr(0, header.size()), header);
}

TEST(MotionCsv, BadInputNamesFileAndLine) {
  const std::string dir = testing::ScratchDir("bad").string();
  WriteMotionCsv(dir + "/angles.csv", dir + "/root.csv", TestMotion());
  const std::string angles = ReadFileToString(dir + "/angles.csv");
  const auto read = [&](const std::string& text) {
    WriteFileAtomically(dir + "/a.csv", text);
    ReadMotionCsv(dir + "/a.csv", dir + "/root.csv", {"root", "knee"}, 120);
  };
  testing::ExpectFileError([&] { read(""); }, "a.csv", "");
  testing::ExpectFileError([&] { read(angles.substr(0, angles.size() / 2)); }, "a.csv", "line");
  testing::ExpectFileError([&] { read(angles + "1,hip,1,0,0,0\n"); }, "a.csv", "line 8");
  testing::ExpectFileError([&] { read(angles + "1,knee,1,0,0,0\n"); }, "a.csv", "line 8");
  testing::ExpectFileError([&] { read("frame,joint,qw,qx,qy,qz\n0,root,2,0,0,0\n"); }, "a.csv", "line 2");
  testing::ExpectFileError([&] { read(testing::RandomBytes(1, 500)); }, "a.csv", "");
}

}  // namespace
}  // namespace mocap
