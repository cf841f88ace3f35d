// mocap import-model: OpenSim models through the binary, and data/models/gait2354.json, the importer's
// output for OpenSim's generic gait2354 with its scaling marker set.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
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
using ::testing::HasSubstr;

// The committed data/models/gait2354.json is what the importer writes today. With MOCAP_REGENERATE_DATA=1
// the test rewrites it instead (then review and commit the difference).
TEST(ImportModel, Gait2354JsonIsTheImportersOutput) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/gait2354_simbody.osim");
  MOCAP_TEST_DATA_PATH(marker_set, "ik/opensim-gait2354/gait2354_Scale_MarkerSet.xml");
  const fs::path dir = testing::ScratchDir("gait2354");
  std::string output;
  ASSERT_EQ(RunMocap(dir, "import-model '" + osim + "' --marker-set '" + marker_set + "' --out gait2354.json",
                     &output),
            0)
      << output;
  EXPECT_THAT(output, HasSubstr("12 segments, 23 coordinates, 39 markers")) << output;
  const fs::path committed = testing::SourceRoot() / "data" / "models" / "gait2354.json";
  const std::string written = ReadFile(dir / "gait2354.json");
  const char* regenerate = std::getenv("MOCAP_REGENERATE_DATA");
  if (regenerate && std::string(regenerate) == "1") {
    fs::copy_file(dir / "gait2354.json", committed, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "rewrote " << committed;
  }
  ASSERT_TRUE(fs::exists(committed)) << committed;
  EXPECT_EQ(nlohmann::json::parse(written), nlohmann::json::parse(ReadFile(committed)))
      << "data/models/gait2354.json differs from the importer's output: run with MOCAP_REGENERATE_DATA=1";
}

TEST(ImportModel, SubjectWithIkSetupCarriesWeightsAndTasks) {
  MOCAP_TEST_DATA_PATH(osim, "ik/opensim-gait2354/OutputReference/subject01_simbody.osim");
  MOCAP_TEST_DATA_PATH(setup, "ik/opensim-gait2354/subject01_Setup_IK.xml");
  const fs::path dir = testing::ScratchDir("subject01");
  std::string output;
  ASSERT_EQ(RunMocap(dir, "import-model '" + osim + "' --ik-setup '" + setup + "' --out model.json", &output),
            0)
      << output;
  EXPECT_THAT(output, HasSubstr("39 markers (31 with IK weight), 4 coordinate tasks")) << output;
  const nlohmann::json model = nlohmann::json::parse(ReadFile(dir / "model.json"));
  EXPECT_EQ(model["coordinate_tasks"].size(), 4u);
  EXPECT_EQ(model["joints"][0]["type"], "coordinate");
}

TEST(ImportModel, UnknownJointKindExitsOneNamingTheJoint) {
  const fs::path dir = testing::ScratchDir("bad");
  std::ofstream(dir / "bad.osim") << R"(<?xml version="1.0"?>
<OpenSimDocument Version="40000"><Model name="bad"><Ground name="ground"/>
<BodySet><objects><Body name="pelvis"/></objects></BodySet>
<JointSet><objects><EllipsoidJoint name="ground_pelvis"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/pelvis</socket_child_frame></EllipsoidJoint></objects></JointSet>
</Model></OpenSimDocument>
)";
  std::string output;
  EXPECT_EQ(RunMocap(dir, "import-model bad.osim --out model.json", &output), 1) << output;
  EXPECT_THAT(output, HasSubstr("bad.osim")) << output;
  EXPECT_THAT(output, HasSubstr("ground_pelvis")) << output;
  EXPECT_THAT(output, HasSubstr("EllipsoidJoint")) << output;
  EXPECT_FALSE(fs::exists(dir / "model.json"));
}

}  // namespace
}  // namespace mocap
