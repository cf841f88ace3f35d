#include "core/io/bvh.h"

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/file_util.h"
#include "core/io/motion_file.h"
#include "tests/core/io/format_test_util.h"
#include "tests/testing/model_builders.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ExpectFileError;
using testing::MaxJointDistanceM;

// A two-joint arm with mixed channel orders and a root offset, in centimetres-free unit 1 (length_to_m = 1).
constexpr char kArmBvh[] =
    "HIERARCHY\r\n"
    "ROOT Base\n"
    "{\n"
    "  OFFSET 1 2 3\n"
    "  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
    "  JOINT Elbow\n"
    "  {\n"
    "    OFFSET 0 -1 0\n"
    "    CHANNELS 3 Xrotation Zrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -0.5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "0 0 0 0 0 0 0 0 0\n"
    "0.5 0.25 -1 30 -20 10 45 15 -60\n";

Eigen::Quaterniond Rot(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis));
}

TEST(Bvh, ComposesChannelsInFileOrder) {
  const MotionFile file = ParseBvh("arm.bvh", kArmBvh, {.length_to_m = 1});
  ASSERT_EQ(file.model.NumJoints(), 3);
  EXPECT_EQ(file.model.JointNames(), (std::vector<std::string>{"Base", "Elbow", "Elbow_end"}));
  EXPECT_EQ(file.model.joint(0).type, JointType::kFree);
  EXPECT_EQ(file.model.joint(1).type, JointType::kBall);
  EXPECT_EQ(file.model.joint(2).type, JointType::kFixed);
  EXPECT_EQ(file.motion.NumFrames(), 2);
  EXPECT_DOUBLE_EQ(file.motion.FrameRateHz(), 30.0);  // 1 / 0.0333333 snapped to the integer.

  // The expected pose, composed by hand from the channel lists (intrinsic, in the order written).
  const Eigen::Quaterniond root = Rot(Eigen::Vector3d::UnitY(), 30) * Rot(Eigen::Vector3d::UnitX(), -20) *
                                  Rot(Eigen::Vector3d::UnitZ(), 10);
  const Eigen::Quaterniond elbow = Rot(Eigen::Vector3d::UnitX(), 45) * Rot(Eigen::Vector3d::UnitZ(), 15) *
                                   Rot(Eigen::Vector3d::UnitY(), -60);
  const Eigen::Vector3d root_position(1.5, 2.25, 2);  // OFFSET + channels.
  const Eigen::Vector3d elbow_position = root_position + root * Eigen::Vector3d(0, -1, 0);
  const Eigen::Vector3d end_position = elbow_position + root * elbow * Eigen::Vector3d(0, -0.5, 0);
  constexpr double kMaxErrorM = 1e-12;  // Same operations in double: rounding only.
  const auto positions = JointPositionsInWorld(file.model, file.motion, 1);
  EXPECT_LT((positions[0] - root_position).norm(), kMaxErrorM);
  EXPECT_LT((positions[1] - elbow_position).norm(), kMaxErrorM);
  EXPECT_LT((positions[2] - end_position).norm(), kMaxErrorM);
  // Frame 0 is the rest pose: the root stands at its OFFSET.
  EXPECT_LT((JointPositionsInWorld(file.model, file.motion, 0)[0] - Eigen::Vector3d(1, 2, 3)).norm(),
            kMaxErrorM);
}

TEST(Bvh, ReadsCmu131) {
  MOCAP_TEST_DATA_PATH(path, "motion/cmu-131-bvh/131_01.bvh");
  const MotionFile file = ReadMotionFile(path);
  int num_moving = 0, num_end = 0;
  for (const Joint& j : file.model.joints()) (j.type == JointType::kFixed ? num_end : num_moving)++;
  EXPECT_EQ(num_moving, 31);  // Hips + 30 joints.
  EXPECT_EQ(file.model.joint(0).name, "Hips");
  EXPECT_GT(num_end, 0);
  EXPECT_EQ(file.motion.NumFrames(), 994);
  EXPECT_DOUBLE_EQ(file.motion.FrameRateHz(), 120.0);
  // The unit choice (CMU, 0.056444 m): the hips of a standing adult are 0.8-1.1 m above the floor, and the
  // lowest foot point near the floor.
  const double hips_height_m = file.motion.RootPositionInWorld(0).y();
  EXPECT_GT(hips_height_m, 0.8);
  EXPECT_LT(hips_height_m, 1.1);
}

TEST(Bvh, WriteReadRoundTripKeepsForwardKinematics) {
  MOCAP_TEST_DATA_PATH(path, "motion/cmu-131-bvh/131_01.bvh");
  const MotionFile original = ReadBvh(path);
  const std::string out = (testing::ScratchDir("bvh") / "131_01.bvh").string();
  WriteBvh(out, original.model, original.motion);
  const MotionFile again = ReadBvh(out);
  EXPECT_EQ(again.model.JointNames(), original.model.JointNames());
  EXPECT_EQ(again.motion.NumFrames(), original.motion.NumFrames());
  EXPECT_DOUBLE_EQ(again.motion.FrameRateHz(), original.motion.FrameRateHz());
  // Shortest round-trip printing: only the degree conversion and the Euler decomposition round (1e-15 rad
  // each, on a chain of ~1 m with ~10 joints).
  constexpr double kMaxErrorM = 1e-9;
  const double max_m = MaxJointDistanceM(original, again);
  EXPECT_LT(max_m, kMaxErrorM);
  std::cout << "131_01 BVH write/read max joint difference: " << max_m << " m\n";
}

TEST(Bvh, WritesNonIdentityRestRotationsKeepingForwardKinematics) {
  std::vector<Joint> joints(3);
  joints[0] = testing::MakeJoint("root", -1, JointType::kFree);
  joints[0].rest_rotation = Rot(Eigen::Vector3d(1, 2, 3).normalized(), 40);
  joints[1] = testing::MakeJoint("a", 0, JointType::kBall, {0.1, 0.2, 0.3});
  joints[1].rest_rotation = Rot(Eigen::Vector3d(0, 1, 0), 89.9999);  // Near the ZYX gimbal lock.
  joints[2] = testing::MakeJoint("a_end", 1, JointType::kFixed, {0, -0.4, 0.1});
  const KinematicModel model("m", joints);
  Motion motion(model.JointNames(), 3, 100);
  for (int f = 0; f < 3; ++f) {
    motion.RootPositionInWorld(f) = Eigen::Vector3d(f, 1, -f);
    motion.LocalRotation(f, 0) = Rot(Eigen::Vector3d(0, 0, 1), 30 * f);
    motion.LocalRotation(f, 1) = Rot(Eigen::Vector3d(1, 0, 1).normalized(), 170 * f);
  }
  const MotionFile again =
      ParseBvh("m.bvh", FormatBvh(model, motion, {.length_to_m = 0.01}), {.length_to_m = 0.01});
  constexpr double kMaxErrorM = 1e-9;
  EXPECT_LT(MaxJointDistanceM({model, motion}, again), kMaxErrorM);
}

TEST(Bvh, BadInputNamesFileAndLine) {
  const std::string good = kArmBvh;
  ExpectFileError([] { ParseBvh("empty.bvh", ""); }, "empty.bvh", "line 1");
  for (const double fraction : {0.05, 0.3, 0.6, 0.9, 0.99}) {
    const std::string cut = good.substr(0, static_cast<std::size_t>(good.size() * fraction));
    ExpectFileError([&] { ParseBvh("cut.bvh", cut); }, "cut.bvh", "line");
  }
  for (unsigned seed = 0; seed < 5; ++seed) {
    const std::string bytes = testing::RandomBytes(seed, 2000);
    ExpectFileError([&] { ParseBvh("random.bvh", bytes); }, "random.bvh", "line");
  }
  const std::string header = good.substr(0, good.find("0 0 0 0"));
  ExpectFileError([&] { ParseBvh("garbage.bvh", header + "1 2 x3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n"); },
                  "garbage.bvh", "line 19");
  ExpectFileError([&] { ParseBvh("extra.bvh", good + "1\n"); }, "extra.bvh", "line 21");
  std::string absurd = good;
  absurd.replace(absurd.find("Frames: 2"), 9, "Frames: 2147483648");
  const std::string message = ExpectFileError([&] { ParseBvh("absurd.bvh", absurd); }, "absurd.bvh", "line");
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  std::string position_channels = good;
  position_channels.replace(position_channels.find("CHANNELS 3 X"), 12, "CHANNELS 4 Xposition X");
  ExpectFileError([&] { ParseBvh("pos.bvh", position_channels); }, "pos.bvh", "line 9");
  std::string duplicate = good;
  duplicate.replace(duplicate.find("Elbow"), 5, "Base");
  ExpectFileError([&] { ParseBvh("dup.bvh", duplicate); }, "dup.bvh", "line 6");
  ExpectFileError([] { ReadBvh("/nonexistent/x.bvh"); }, "/nonexistent/x.bvh", "");
  // 100000 nested joints (1.4 MB): an error at the 201st level, not a stack overflow.
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n";
  for (int level = 0; level < 100000; ++level)
    deep += "JOINT j" + std::to_string(level) + " { OFFSET 0 0 0\n";
  ExpectFileError([&] { ParseBvh("deep.bvh", deep); }, "deep.bvh:line 205", "nested more than 200 levels");
}

}  // namespace
}  // namespace mocap
