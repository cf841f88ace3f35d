#include "core/io/model_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/model_builders.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::MakeJoint;

using ::testing::HasSubstr;

KinematicModel Leg() {
  std::vector<Joint> joints(4);
  joints[0] = MakeJoint("pelvis", -1, JointType::kFree);
  joints[0].capsule = Capsule{{-0.1, 0, 0}, {0.1, 0, 0}, 0.12};
  joints[1] = MakeJoint("hip_r", 0, JointType::kBall, {0.09, -0.07, 0});
  joints[1].limits_rad = {{-0.5, 2.0}, {-0.8, 0.6}, {-0.7, 0.7}};
  joints[2] = MakeJoint("knee_r", 1, JointType::kHinge, {0, -0.42, 0});
  joints[2].axes = {Eigen::Vector3d::UnitX()};
  joints[2].limits_rad = {{-2.4, 0.05}};
  joints[2].rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  joints[1].static_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 0.6, 0.8)));
  joints[3] = MakeJoint("ankle_r", 2, JointType::kUniversal, {0, -0.41, 0});
  joints[3].axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()};
  std::vector<Marker> markers = {{"RASI", 0, {0.12, 0.05, 0.1}, 1, 0.014, {0.01, 0.02, 0.03}},
                                 {"RKNE", 2, {0.05, 0, 0}, 0.5, 0.01}};
  return KinematicModel("leg", joints, markers);
}

TEST(ModelJson, RoundTrip) {
  const KinematicModel model = Leg();
  const std::string path = (testing::ScratchDir("model") / "model.json").string();
  WriteModelJson(path, model);
  const KinematicModel back = ReadModelJson(path);
  ASSERT_EQ(back.NumJoints(), model.NumJoints());
  EXPECT_EQ(back.Name(), "leg");
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& a = model.joint(j);
    const Joint& b = back.joint(j);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.offset_in_parent, b.offset_in_parent);
    EXPECT_TRUE(a.rest_rotation.isApprox(b.rest_rotation, 1e-15));
    EXPECT_TRUE(a.static_rotation.isApprox(b.static_rotation, 1e-12));
    EXPECT_EQ(a.axes, b.axes);
    ASSERT_EQ(a.limits_rad.size(), b.limits_rad.size());
    for (std::size_t k = 0; k < a.limits_rad.size(); ++k) {
      // Limits are stored in degrees: equal to the rounding of two conversions.
      EXPECT_NEAR(a.limits_rad[k].first, b.limits_rad[k].first, 1e-15);
      EXPECT_NEAR(a.limits_rad[k].second, b.limits_rad[k].second, 1e-15);
    }
    EXPECT_EQ(a.capsule.has_value(), b.capsule.has_value());
  }
  ASSERT_EQ(back.NumMarkers(), 2);
  EXPECT_EQ(back.marker(1).name, "RKNE");
  EXPECT_EQ(back.marker(1).segment, 2);
  EXPECT_EQ(back.marker(1).offset_in_segment, model.marker(1).offset_in_segment);
  EXPECT_EQ(back.marker(1).weight, 0.5);
  EXPECT_EQ(back.marker(1).diameter_m, 0.01);
  EXPECT_EQ(back.marker(0).placement_sd_m, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(back.marker(1).placement_sd_m, Eigen::Vector3d::Zero());
}

std::string ModelErrorOf(const nlohmann::json& json) {
  try {
    ModelFromJson(json, "model.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelJson, UnknownParentNamesTheJoint) {
  nlohmann::json json = ModelToJson(Leg());
  json["joints"][2]["parent"] = "femur";
  EXPECT_THAT(ModelErrorOf(json),
              HasSubstr("model.json:joints[2].parent: parent 'femur' is not listed before"));
}

TEST(ModelJson, UnknownJointTypeIsRejected) {
  nlohmann::json json = ModelToJson(Leg());
  json["joints"][1]["type"] = "spherical";
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("joints[1].type"));
}

TEST(ModelJson, MarkerOnUnknownSegmentIsRejected) {
  nlohmann::json json = ModelToJson(Leg());
  json["markers"][0]["segment"] = "tibia";
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("markers[0].segment: unknown segment 'tibia'"));
}

TEST(ModelJson, HingeNeedsOneAxis) {
  nlohmann::json json = ModelToJson(Leg());
  json["joints"][2]["axes"].push_back({0, 1, 0});
  // The model's constructor checks the axes; the reader adds the file and where the joints are.
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("model.json:joints: "));
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("needs 1 axes, has 2"));
}

TEST(ModelJson, WhatTheModelRejectsIsAnErrorNamingTheFile) {
  nlohmann::json json = ModelToJson(Leg());
  json["joints"][3]["name"] = json["joints"][1]["name"];
  // A name used twice is the reader's own check, at the second use.
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("model.json:joints[3].name: "));
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("used twice"));
  json = ModelToJson(Leg());
  json["markers"][1]["weight"] = -1;
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("model.json:markers: "));
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("RKNE"));
  json = ModelToJson(Leg());
  json["joints"] = nlohmann::json::array();
  EXPECT_THAT(ModelErrorOf(json), HasSubstr("model.json:joints: "));
}

TEST(ModelJson, NonFiniteOffsetIsRejected) {
  // JSON has no NaN; nlohmann writes it as null, which must not read back as a number.
  nlohmann::json json = ModelToJson(Leg());
  json["joints"][1]["offset_m"][0] = std::nan("");
  EXPECT_THAT(ModelErrorOf(nlohmann::json::parse(json.dump())),
              HasSubstr("joints[1].offset_m[0]: expected a number"));
}

}  // namespace
}  // namespace mocap
