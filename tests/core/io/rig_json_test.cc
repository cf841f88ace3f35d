#include "core/io/rig_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

CameraRig TwoCameras() {
  CameraRig rig;
  for (int i = 0; i < 2; ++i) {
    Camera c;
    c.name = "cam0" + std::to_string(i + 1);
    c.width_px = 1920;
    c.height_px = 1080;
    c.fx_px() = 1400.125 + i;
    c.fy_px() = 1401.5;
    c.cx_px() = 959.5;
    c.cy_px() = 539.25;
    c.SetDistortion({-0.12, 0.034, 1e-4, -2e-4, 0.001});
    c.cam_from_world =
        Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.7 * (i + 1), Eigen::Vector3d(0, 1, 0.2).normalized())),
                Eigen::Vector3d(0.1 * i, -1.2, 3.7));
    rig.cameras.push_back(c);
  }
  return rig;
}

TEST(RigJson, RoundTripIsExactToRotationPrecision) {
  const CameraRig rig = TwoCameras();
  const std::string path = (testing::ScratchDir("rig") / "rig.json").string();
  WriteRigJson(path, rig);
  const CameraRig back = ReadRigJson(path);
  ASSERT_EQ(back.NumCameras(), 2);
  for (int i = 0; i < 2; ++i) {
    const Camera& a = rig.cameras[i];
    const Camera& b = back.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.model, b.model);
    EXPECT_EQ(a.intrinsics, b.intrinsics);
    EXPECT_EQ(a.width_px, b.width_px);
    // R goes through a 3x3 matrix and re-orthonormalisation: equal to rounding.
    EXPECT_LT((a.cam_from_world.RotationMatrix() - b.cam_from_world.RotationMatrix()).norm(), 1e-15);
    EXPECT_EQ(a.cam_from_world.translation, b.cam_from_world.translation);
  }
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = (testing::ScratchDir("bad") / name).string();
  WriteFileAtomically(path, text);
  return path;
}

std::string RigErrorOf(const std::string& path) {
  try {
    ReadRigJson(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RigJson, TruncatedFileNamesFileAndLine) {
  std::string text = RigToJson(TwoCameras()).dump(2);
  const std::string path = WriteText("rig.json", text.substr(0, text.size() / 2));
  const std::string message = RigErrorOf(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("line "));
}

TEST(RigJson, WrongTypeNamesTheField) {
  nlohmann::json json = RigToJson(TwoCameras());
  json["cameras"][1]["fx_px"] = "fast";
  const std::string message = RigErrorOf(WriteText("rig.json", json.dump()));
  EXPECT_THAT(message, HasSubstr("cameras[1].fx_px"));
  EXPECT_THAT(message, HasSubstr("expected a number"));
}

TEST(RigJson, NotARotationIsRejected) {
  nlohmann::json json = RigToJson(TwoCameras());
  json["cameras"][0]["cam_from_world"]["R"][0][0] = 2.0;
  EXPECT_THAT(RigErrorOf(WriteText("rig.json", json.dump())), HasSubstr("cameras[0].cam_from_world.R"));
}

TEST(RigJson, DuplicateCameraNameIsRejected) {
  nlohmann::json json = RigToJson(TwoCameras());
  json["cameras"][1]["name"] = "cam01";
  EXPECT_THAT(RigErrorOf(WriteText("rig.json", json.dump())), HasSubstr("used twice"));
}

TEST(RigJson, WritesTheCameraModel) { EXPECT_EQ(RigToJson(TwoCameras())["cameras"][1]["model"], "opencv"); }

TEST(RigJson, CameraWithoutModelIsOpenCv) {
  nlohmann::json json = RigToJson(TwoCameras());
  json["cameras"][0].erase("model");
  const CameraRig rig = RigFromJson(json, "rig.json");
  EXPECT_EQ(rig.cameras[0].model, CameraModel::kOpenCv);
  EXPECT_EQ(rig.cameras[0].intrinsics, TwoCameras().cameras[0].intrinsics);
}

TEST(RigJson, UnknownModelNamesTheJsonPath) {
  nlohmann::json json = RigToJson(TwoCameras());
  json["cameras"][1]["model"] = "kannala-brandt";
  const std::string message = RigErrorOf(WriteText("rig.json", json.dump()));
  EXPECT_THAT(message, HasSubstr("cameras[1].model"));
  EXPECT_THAT(message, HasSubstr("unknown camera model 'kannala-brandt'"));
}

TEST(RigJson, EmptyAndMissingFilesAreErrors) {
  EXPECT_THAT(RigErrorOf(WriteText("empty.json", "")), HasSubstr("invalid JSON"));
  EXPECT_THAT(RigErrorOf("/nonexistent/rig.json"), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace mocap
