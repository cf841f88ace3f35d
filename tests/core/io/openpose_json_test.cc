#include "core/io/openpose_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

// A BODY_25B frame whose keypoint k sits at (10 k, 20 k + offset) with confidence 0.04 k (keypoint 0: not
// found).
std::string Frame(double offset, int num_people = 1) {
  std::string people;
  for (int p = 0; p < num_people; ++p) {
    std::string values;
    for (int k = 0; k < 25; ++k) {
      values += (k ? ", " : "") + std::to_string(10 * k + 1000 * p) + ", " + std::to_string(20 * k + offset) +
                ", " + std::to_string(0.04 * k);
    }
    people += std::string(p ? ", " : "") + R"({"person_id": [-1], "pose_keypoints_2d": [)" + values + "]}";
  }
  return R"({"version": 1.3, "people": [)" + people + "]}";
}

TEST(OpenPoseJson, Body25bTableHasTheIssuesIndices) {
  const auto& names = OpenPoseKeypointNames("body25b");
  ASSERT_EQ(names.size(), 25u);
  EXPECT_EQ(names[12], "RHip");
  EXPECT_EQ(names[22], "RBigToe");
  EXPECT_EQ(names[17], "Neck");
  EXPECT_EQ(names[18], "Head");
  EXPECT_EQ(names[9], "LWrist");
  EXPECT_EQ(OpenPoseKeypointNames("body25")[8], "MidHip");
  EXPECT_THROW(OpenPoseKeypointNames("coco"), std::invalid_argument);
}

TEST(OpenPoseJson, FrameGivesLabelledWeightedObservationsWithoutTheMissingOnes) {
  const auto obs = ParseOpenPoseFrame("f.json", Frame(0.5, 2), 25, 1, 3);
  ASSERT_EQ(obs.size(), 24u);  // Keypoint 0 has confidence 0.
  EXPECT_EQ(obs[0].label, 1);
  EXPECT_EQ(obs[0].camera, 3);
  EXPECT_EQ(obs[0].pixel_px, Eigen::Vector2d(1010, 20.5));
  EXPECT_FLOAT_EQ(obs[0].weight, 0.04f);
  EXPECT_TRUE(ParseOpenPoseFrame("f.json", Frame(0), 25, 1, 0).empty());  // No second person.
  // Pose2Sim's association marks a camera that did not see the person with an empty object.
  EXPECT_TRUE(ParseOpenPoseFrame("f.json", "{\"people\": [{}]}", 25, 0, 0).empty());
}

TEST(OpenPoseJson, BadFramesNameTheFileAndField) {
  auto message = [](const std::string& text) {
    try {
      ParseOpenPoseFrame("cam1/f.json", text, 25, 0, 0);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("{\"people\": [{\"pose_keypoints_2d\": [1, 2"), HasSubstr("cam1/f.json:line 1"));
  EXPECT_THAT(message("{\"version\": 1}"), HasSubstr("people"));
  EXPECT_THAT(message("{\"people\": 3}"), HasSubstr("cam1/f.json"));
  EXPECT_THAT(message("{\"people\": [{\"person_id\": [-1]}]}"), HasSubstr("pose_keypoints_2d"));
  EXPECT_THAT(message("{\"people\": [{\"pose_keypoints_2d\": [1, 2, 0.5]}]}"),
              HasSubstr("expected 75 numbers"));
  std::string bad = Frame(0);
  bad.replace(bad.rfind("0.96"), 4, "1.50");  // Keypoint 24's confidence.
  EXPECT_THAT(message(bad), HasSubstr("pose_keypoints_2d[74]"));
  EXPECT_THAT(message("[1, 2]"), HasSubstr("people"));
}

TEST(OpenPoseJson, FoldersBecomeATakeInFileNameOrder) {
  const auto dir = testing::ScratchDir("openpose");
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  // Written out of order; the frame is in the y offset.
  for (int f : {2, 0, 1}) {
    WriteFileAtomically(dir / "a" / ("a_00000000000" + std::to_string(f) + "_keypoints.json"), Frame(f));
  }
  WriteFileAtomically(dir / "b" / "b.0000.json", Frame(100));
  WriteFileAtomically(dir / "b" / "notes.txt", "not a frame");
  const Take take = ReadOpenPoseTake({{"camA", (dir / "a").string()}, {"camB", (dir / "b").string()}},
                                     {.names = "body25b", .frame_rate_hz = 30});
  EXPECT_EQ(take.num_frames, 3);
  EXPECT_EQ(take.frame_rate_hz, 30);
  EXPECT_EQ(take.cameras, (std::vector<std::string>{"camA", "camB"}));
  EXPECT_EQ(take.labels, OpenPoseKeypointNames("body25b"));
  ASSERT_EQ(take.observations.Frame(0).size(), 48u);
  EXPECT_EQ(take.observations.Frame(0)[0].pixel_px.y(), 20);  // Label 1 of frame 0 of camA.
  EXPECT_EQ(take.observations.Frame(0)[24].camera, 1);
  EXPECT_EQ(take.observations.Frame(0)[24].pixel_px.y(), 120);
  ASSERT_EQ(take.observations.Frame(2).size(), 24u);  // camB has one file only.
  EXPECT_EQ(take.observations.Frame(2)[0].pixel_px.y(), 22);
}

TEST(OpenPoseJson, MissingOrEmptyFoldersAndBadArgumentsAreErrors) {
  const auto dir = testing::ScratchDir("openpose_bad");
  std::filesystem::create_directories(dir / "empty");
  EXPECT_THROW(ReadOpenPoseTake({{"c", (dir / "none").string()}}), Error);
  try {
    ReadOpenPoseTake({{"c", (dir / "empty").string()}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no *.json"));
  }
  EXPECT_THROW(ReadOpenPoseTake({{"c", (dir / "empty").string()}, {"c", (dir / "empty").string()}}),
               std::invalid_argument);
  EXPECT_THROW(ReadOpenPoseTake({}), std::invalid_argument);
  EXPECT_THROW(ReadOpenPoseTake({{"c", (dir / "empty").string()}}, {.frame_rate_hz = 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mocap
