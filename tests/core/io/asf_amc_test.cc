#include "core/io/asf_amc.h"

#include <array>
#include <map>

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/bvh.h"
#include "core/io/motion_file.h"
#include "tests/core/io/format_test_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::ExpectFileError;
using testing::MaxJointDistanceM;

// A small skeleton that exercises what CMU's files do not: a root order with rotations in ZYX order, a root
// axis and orientation, bone axes in other orders, 2-dof bones in non-xyz order, radians, CRLF, comments,
// parentheses.
constexpr char kAsf[] =
    "# test skeleton\r\n"
    ":version 1.10\r\n"
    ":name test\r\n"
    ":units\r\n"
    "  mass 1.0\r\n"
    "  length 0.5\r\n"
    "  angle deg\r\n"
    ":documentation\r\n"
    "  free text: ignored\r\n"
    ":root\r\n"
    "  order TX TY TZ RZ RY RX\r\n"
    "  axis ZXY\r\n"
    "  position 0 1 0\r\n"
    "  orientation 10 -20 30\r\n"
    ":bonedata\r\n"
    "  begin\r\n"
    "    id 1\r\n"
    "    name spine\r\n"
    "    direction 0 2 0\r\n"  // Not unit: normalised.
    "    length 3\r\n"
    "    axis 5 10 15 ZYX\r\n"
    "    dof rx ry rz\r\n"
    "    limits (-90.0 90.0)\r\n"
    "           (-45 45)\r\n"
    "           (-30 30)\r\n"
    "  end\r\n"
    "  begin\r\n"
    "    id 2\r\n"
    "    name arm\r\n"
    "    direction 0.6 0 0.8\r\n"
    "    length 2\r\n"
    "    axis 0 0 -40 XYZ\r\n"
    "    dof rz rx\r\n"
    "    limits (-170 10) (0 120)\r\n"
    "  end\r\n"
    "  begin\r\n"
    "    id 3\r\n"
    "    name hand\r\n"
    "    direction 1 0 0\r\n"
    "    length 0.5\r\n"
    "    axis 90 0 0 YZX\r\n"
    "    dof ry\r\n"
    "  end\r\n"
    "  begin\r\n"
    "    id 4\r\n"
    "    name leg\r\n"
    "    direction 0 -1 0\r\n"
    "    length 4\r\n"
    "    axis 0 0 0 XYZ\r\n"
    "  end\r\n"
    ":hierarchy\r\n"
    "  begin\r\n"
    "    root spine leg\r\n"
    "    spine arm\r\n"
    "    arm hand\r\n"
    "  end\r\n";

constexpr char kAmc[] =
    "#!OML:ASF test.asf\r\n"
    ":FULLY-SPECIFIED\r\n"
    ":RADIANS\r\n"
    "1\r\n"
    "root 0.1 2.0 -0.3 0.2 -0.4 0.6\r\n"
    "spine 0.3 -0.2 0.5\r\n"
    "arm -1.2 0.7\r\n"
    "hand 0.9\r\n"
    "2\r\n"
    "root 1 2 3 -1.0 0.5 2.5\r\n"
    "spine -0.6 1.1 -0.1\r\n"
    "arm 0.4 -0.3\r\n"
    "hand -1.4\r\n";

// ---- An independent, literal implementation of Acclaim's definition with row vectors and 4x4 matrices. ----
using Matrix4 = Eigen::Matrix4d;

// Elementary rotations in row-vector form (v' = v R), written out by hand.
Matrix4 RowRotation(char axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix4 r = Matrix4::Identity();
  if (axis == 'x') {
    r(1, 1) = c;
    r(1, 2) = s;
    r(2, 1) = -s;
    r(2, 2) = c;
  } else if (axis == 'y') {
    r(0, 0) = c;
    r(0, 2) = -s;
    r(2, 0) = s;
    r(2, 2) = c;
  } else {
    r(0, 0) = c;
    r(0, 1) = s;
    r(1, 0) = -s;
    r(1, 1) = c;
  }
  return r;
}
Matrix4 RowTranslation(const Eigen::Vector3d& t) {
  Matrix4 m = Matrix4::Identity();
  m.block<1, 3>(3, 0) = t.transpose();
  return m;
}
// Rotations applied in the listed order: v' = v R1 R2 R3.
Matrix4 RowSequence(const std::string& axes, const std::vector<double>& angles) {
  Matrix4 m = Matrix4::Identity();
  for (std::size_t k = 0; k < axes.size(); ++k) m = m * RowRotation(axes[k], angles[k]);
  return m;
}

struct TestBone {
  std::string name, parent;
  Eigen::Vector3d direction;
  double length;
  std::string axis_order;
  std::vector<double> axis_deg;
  std::string dof;
};

// World positions (file units) of each bone's start and of each leaf's end, by L = C^-1 M C B chained to the
// root.
std::map<std::string, Eigen::Vector3d> AcclaimPositions(
    const std::vector<double>& root_values, const std::map<std::string, std::vector<double>>& dofs) {
  constexpr double kDeg = M_PI / 180;
  const std::vector<TestBone> bones = {
      {"spine", "root", Eigen::Vector3d(0, 1, 0), 3, "zyx", {5 * kDeg, 10 * kDeg, 15 * kDeg}, "xyz"},
      {"arm", "spine", Eigen::Vector3d(0.6, 0, 0.8), 2, "xyz", {0, 0, -40 * kDeg}, "zx"},
      {"hand", "arm", Eigen::Vector3d(1, 0, 0), 0.5, "yzx", {90 * kDeg, 0, 0}, "y"},
      {"leg", "root", Eigen::Vector3d(0, -1, 0), 4, "xyz", {0, 0, 0}, ""}};
  std::map<std::string, Matrix4> global;
  std::map<std::string, Eigen::Vector3d> out;
  // Root: C from orientation in axis order ZXY, M from RZ RY RX (order), B = root translation.
  const Matrix4 c_root = RowSequence("zxy", {10 * kDeg, -20 * kDeg, 30 * kDeg});
  const Matrix4 m_root = RowSequence("zyx", {root_values[3], root_values[4], root_values[5]});
  global["root"] = c_root.inverse() * m_root * c_root *
                   RowTranslation(Eigen::Vector3d(root_values[0], root_values[1], root_values[2]));
  std::map<std::string, Eigen::Vector3d> bone_vector;
  for (const TestBone& b : bones) bone_vector[b.name] = b.direction * b.length;
  for (const TestBone& b : bones) {
    const Matrix4 c = RowSequence(b.axis_order, b.axis_deg);
    const Matrix4 m = b.dof.empty() ? Matrix4::Identity() : RowSequence(b.dof, dofs.at(b.name));
    const Eigen::Vector3d start_in_parent =
        b.parent == "root" ? Eigen::Vector3d::Zero() : bone_vector[b.parent];
    global[b.name] = c.inverse() * m * c * RowTranslation(start_in_parent) * global[b.parent];
    const Eigen::RowVector4d origin(0, 0, 0, 1);
    out[b.name] = (origin * global[b.name]).head<3>().transpose();
    const Eigen::RowVector4d end(bone_vector[b.name].x(), bone_vector[b.name].y(), bone_vector[b.name].z(),
                                 1);
    out[b.name + "_end"] = (end * global[b.name]).head<3>().transpose();
  }
  out["root"] = (Eigen::RowVector4d(0, 0, 0, 1) * global["root"]).head<3>().transpose();
  return out;
}

TEST(AsfAmc, ForwardKinematicsEqualsAcclaimDefinition) {
  const MotionFile file = ParseAsfAmc("test.asf", kAsf, "test.amc", kAmc);
  EXPECT_EQ(file.model.JointNames(),
            (std::vector<std::string>{"root", "spine", "arm", "hand", "hand_end", "leg", "leg_end"}));
  EXPECT_EQ(file.model.joint(*file.model.JointIndex("spine")).type, JointType::kBall);
  EXPECT_EQ(file.model.joint(*file.model.JointIndex("arm")).type, JointType::kUniversal);
  EXPECT_EQ(file.model.joint(*file.model.JointIndex("hand")).type, JointType::kHinge);
  EXPECT_EQ(file.model.joint(*file.model.JointIndex("leg")).type, JointType::kFixed);
  ASSERT_EQ(file.motion.NumFrames(), 2);
  const double to_m = 0.0254 / 0.5;
  const std::vector<std::vector<double>> roots = {{0.1, 2.0, -0.3, 0.2, -0.4, 0.6},
                                                  {1, 2, 3, -1.0, 0.5, 2.5}};
  const std::vector<std::map<std::string, std::vector<double>>> dofs = {
      {{"spine", {0.3, -0.2, 0.5}}, {"arm", {-1.2, 0.7}}, {"hand", {0.9}}},
      {{"spine", {-0.6, 1.1, -0.1}}, {"arm", {0.4, -0.3}}, {"hand", {-1.4}}}};
  constexpr double kMaxErrorM = 1e-9;  // Two exact formulations in double: rounding only (~1e-15 m).
  double max_m = 0;
  for (int f = 0; f < 2; ++f) {
    const auto expected = AcclaimPositions(roots[f], dofs[f]);
    const auto positions = JointPositionsInWorld(file.model, file.motion, f);
    for (int j = 0; j < file.model.NumJoints(); ++j) {
      const double error_m = (positions[j] - expected.at(file.model.joint(j).name) * to_m).norm();
      EXPECT_LT(error_m, kMaxErrorM) << file.model.joint(j).name << " frame " << f;
      max_m = std::max(max_m, error_m);
    }
  }
  std::cout << "synthetic ASF/AMC vs direct Acclaim formula: max " << max_m << " m\n";
  // Hinge and universal axes/limits follow the dof order; limits in radians.
  const Joint& arm = file.model.joint(*file.model.JointIndex("arm"));
  ASSERT_EQ(arm.limits_rad.size(), 2u);
  EXPECT_NEAR(arm.limits_rad[0].first, 0, 1e-12);                  // rx (applied last)...
  EXPECT_NEAR(arm.limits_rad[0].second, 120 * M_PI / 180, 1e-12);  // ...is axes[0].
}

TEST(AsfAmc, AsfAloneGivesRestPose) {
  const MotionFile file = ParseAsf("test.asf", kAsf);
  ASSERT_EQ(file.motion.NumFrames(), 1);
  const auto positions = JointPositionsInWorld(file.model, file.motion, 0);
  const double to_m = 0.0254 / 0.5;
  constexpr double kMaxErrorM = 1e-12;
  EXPECT_LT((positions[*file.model.JointIndex("root")] - Eigen::Vector3d(0, to_m, 0)).norm(), kMaxErrorM);
  EXPECT_LT((positions[*file.model.JointIndex("arm")] - Eigen::Vector3d(0, 4 * to_m, 0)).norm(), kMaxErrorM);
  EXPECT_LT((positions[*file.model.JointIndex("leg_end")] - Eigen::Vector3d(0, -3 * to_m, 0)).norm(),
            kMaxErrorM);
}

struct RealCase {
  const char* asf;
  const char* amc;
  int num_frames;
};

TEST(AsfAmc, ReadsCmuFilesAndMatchesTheirBvhConversion) {
  for (const RealCase& c : {RealCase{"motion/cmu-35-asfamc/35.asf", "motion/cmu-35-asfamc/35_01.amc", 358},
                            RealCase{"motion/cmu-backflip-asfamc/backflip.asf",
                                     "motion/cmu-backflip-asfamc/backflip.amc", 247}}) {
    MOCAP_TEST_DATA_PATH(asf, c.asf);
    MOCAP_TEST_DATA_PATH(amc, c.amc);
    const MotionFile file = ReadMotionFile(amc, asf);
    int num_bones = 0;
    for (const Joint& j : file.model.joints()) num_bones += j.name != "root" && !j.name.ends_with("_end");
    EXPECT_EQ(num_bones, 30) << c.asf;
    EXPECT_EQ(file.motion.NumFrames(), c.num_frames) << c.amc;
    EXPECT_DOUBLE_EQ(file.motion.FrameRateHz(), 120.0);
    // Units: CMU's 0.056444 m per unit puts the hips of a standing or walking adult 0.7-1.2 m up in frame 0.
    EXPECT_GT(file.motion.RootPositionInWorld(0).y(), 0.7) << c.amc;
    EXPECT_LT(file.motion.RootPositionInWorld(0).y(), 1.2) << c.amc;
    // The same motion written to BVH and read back: FK agrees at every joint of every frame.
    const std::string bvh = (testing::ScratchDir("asf") / "out.bvh").string();
    WriteBvh(bvh, file.model, file.motion);
    const MotionFile again = ReadBvh(bvh);
    EXPECT_EQ(again.model.JointNames(), file.model.JointNames());
    constexpr double kMaxErrorM = 1e-6;  // The acceptance bound; shortest printing gives ~1e-12 m.
    const double max_m = MaxJointDistanceM(file, again);
    EXPECT_LT(max_m, kMaxErrorM) << c.amc;
    std::cout << c.amc << ": ASF/AMC vs written BVH FK max difference " << max_m << " m\n";
  }
}

TEST(AsfAmc, AmcFindsTheSingleAsfBesideIt) {
  MOCAP_TEST_DATA_PATH(amc, "motion/cmu-35-asfamc/35_01.amc");
  EXPECT_EQ(ReadMotionFile(amc).motion.NumFrames(), 358);
  const std::string dir = testing::ScratchDir("lonely").string();
  WriteFileAtomically(dir + "/a.amc", kAmc);
  ExpectFileError([&] { ReadMotionFile(dir + "/a.amc"); }, "a.amc", "0 .asf files");
}

TEST(AsfAmc, BadInputNamesFileAndLine) {
  const std::string asf = kAsf, amc = kAmc;
  ExpectFileError([] { ParseAsf("empty.asf", ""); }, "empty.asf", "line 1");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "empty.amc", ""); }, "empty.amc", "line 1");
  for (const double fraction : {0.05, 0.3, 0.5, 0.7, 0.95}) {
    const std::string cut = asf.substr(0, static_cast<std::size_t>(asf.size() * fraction));
    ExpectFileError([&] { ParseAsf("cut.asf", cut); }, "cut.asf", "line");
  }
  for (const double fraction : {0.1, 0.35, 0.6, 0.97}) {
    const std::string cut = amc.substr(0, static_cast<std::size_t>(amc.size() * fraction));
    ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "cut.amc", cut); }, "cut.amc", "line");
  }
  for (unsigned seed = 0; seed < 5; ++seed) {
    const std::string bytes = testing::RandomBytes(seed, 3000);
    ExpectFileError([&] { ParseAsf("random.asf", bytes); }, "random.asf", "line");
    ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "random.amc", bytes); }, "random.amc", "line");
  }
  const std::string amc_header = amc.substr(0, amc.find("1\r\n"));
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc_header + "1\r\nroot 1 2 3 x 5 6\r\n"); },
                  "g.amc", "line 5");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc_header + "1\r\nroot 1 2 3\r\n"); }, "g.amc",
                  "line 5");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc_header + "1\r\nelbow 1\r\n"); }, "g.amc",
                  "line 5");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc + "7\r\n"); }, "g.amc", "line 14");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc + "2147483648\r\n"); }, "g.amc", "line 14");
  // Every frame must list the root and every bone with dof: a bone left out is an error, not an identity.
  std::string missing_bone = amc;
  missing_bone.erase(missing_bone.rfind("hand -1.4\r\n"));
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", missing_bone); }, "g.amc",
                  "frame 2 has no line for bone 'hand'");
  ExpectFileError([&] { ParseAsfAmc("t.asf", asf, "g.amc", amc_header + "1\r\n2\r\n3\r\n"); }, "g.amc",
                  "line 5: frame 1 has no root line");
  std::string bad_dof = asf;
  bad_dof.replace(bad_dof.find("dof ry"), 6, "dof tx");
  ExpectFileError([&] { ParseAsf("dof.asf", bad_dof); }, "dof.asf", "line 42");
  std::string orphan = asf;
  orphan.replace(orphan.find("    arm hand\r\n"), 14, "");
  ExpectFileError([&] { ParseAsf("orphan.asf", orphan); }, "orphan.asf", "not connected");
}

}  // namespace
}  // namespace mocap
