#include "core/io/motion_file.h"

#include <gtest/gtest.h>

#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

TEST(MotionFile, DispatchesByExtension) {
  MOCAP_TEST_DATA_PATH(bvh, "motion/cmu-131-bvh/131_01.bvh");
  MOCAP_TEST_DATA_PATH(asf, "motion/cmu-backflip-asfamc/backflip.asf");
  MOCAP_TEST_DATA_PATH(amc, "motion/cmu-backflip-asfamc/backflip.amc");
  EXPECT_EQ(ReadMotionFile(bvh).motion.NumFrames(), 994);
  const MotionFile skeleton = ReadMotionFile(asf);
  EXPECT_EQ(skeleton.motion.NumFrames(), 1);
  const MotionFile motion = ReadMotionFile(amc);  // Finds backflip.asf beside it.
  EXPECT_EQ(motion.motion.NumFrames(), 247);
  EXPECT_EQ(motion.model.JointNames(), skeleton.model.JointNames());
}

TEST(MotionFile, RejectsUnknownExtension) {
  testing::ExpectFileError([] { ReadMotionFile("walk.fbx"); }, "walk.fbx", "unknown motion file type");
}

}  // namespace
}  // namespace mocap
