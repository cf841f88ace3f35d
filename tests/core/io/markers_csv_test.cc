#include "core/io/markers_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

TEST(MarkersCsv, RoundTripKeepsMissingSamplesAndResiduals) {
  MarkerTrajectories markers({"LASI", "RASI"}, 4, 100);
  markers.Set(0, 0, {{0.1, 0.9, -0.2}, 0.0012, std::nullopt});
  markers.Set(0, 1, {{0.3, 0.91, -0.2}, std::nullopt, std::nullopt});
  markers.Set(3, 1, {{1.0 / 3.0, 2e-9, -7}, 0.0, std::nullopt});
  const std::string path = (testing::ScratchDir("markers") / "markers.csv").string();
  WriteMarkersCsv(path, markers);
  const MarkerTrajectories back = ReadMarkersCsv(path, 100, 4);
  EXPECT_EQ(back.MarkerNames(), markers.MarkerNames());
  EXPECT_EQ(back.NumFrames(), 4);
  EXPECT_EQ(back.NumMissing(), 5);
  EXPECT_EQ(back.NumFramesWithGaps(), 3);
  EXPECT_EQ(back.At(3, 1)->position_in_world, markers.At(3, 1)->position_in_world);
  EXPECT_EQ(back.At(0, 0)->residual_m, 0.0012);
  EXPECT_FALSE(back.At(0, 1)->residual_m.has_value());
  EXPECT_FALSE(back.At(1, 0).has_value());
}

// A 20-camera lab: every contributing camera is kept (C3D keeps cameras 0-6 only, c3d_test).
TEST(MarkersCsv, CamerasOfATwentyCameraLabRoundTrip) {
  MarkerTrajectories markers({"LASI", "RASI"}, 3, 100);
  markers.Set(0, 0, {{0.1, 0.9, -0.2}, 0.001, CameraSet{0, 3, 6, 7, 12, 19}});
  markers.Set(1, 0, {{0.1, 0.9, -0.2}, std::nullopt, CameraSet{}});
  markers.Set(1, 1, {{0.3, 0.9, -0.2}, std::nullopt, std::nullopt});
  markers.Set(2, 1, {{0.3, 0.9, -0.2}, std::nullopt, CameraSet{70, 1}});
  const std::string path = (testing::ScratchDir("cameras") / "markers.csv").string();
  WriteMarkersCsv(path, markers);
  const std::string text = ReadFileToString(path);
  EXPECT_THAT(text, HasSubstr("frame,marker,x_m,y_m,z_m,residual_m,cameras\n"));
  EXPECT_THAT(text, HasSubstr(",0.001,0;3;6;7;12;19\n"));
  EXPECT_THAT(text, HasSubstr(",,none\n"));
  const MarkerTrajectories back = ReadMarkersCsv(path, 100, 3);
  EXPECT_EQ(back.At(0, 0)->cameras, markers.At(0, 0)->cameras);
  EXPECT_EQ(back.At(0, 0)->cameras->Size(), 6);
  EXPECT_TRUE(back.At(1, 0)->cameras->Empty());
  EXPECT_FALSE(back.At(1, 1)->cameras.has_value());
  EXPECT_EQ(back.At(2, 1)->cameras->Indices(), (std::vector<int>{1, 70}));
}

// Gap-filled samples carry the `filled` column; measured ones 0; a bad flag is an error naming the line.
TEST(MarkersCsv, FilledFlagRoundTrips) {
  MarkerTrajectories markers({"A", "B"}, 2, 100);
  markers.Set(0, 0, {{0.1, 0.9, -0.2}, 0.001, CameraSet{1, 2}});
  MarkerSample filled{{0.2, 0.9, -0.2}, std::nullopt, CameraSet{}};
  filled.filled = true;
  markers.Set(1, 0, filled);
  markers.Set(1, 1, {{0.3, 0.9, -0.2}, std::nullopt, std::nullopt});
  const std::string path = (testing::ScratchDir("filled") / "markers.csv").string();
  WriteMarkersCsv(path, markers);
  const std::string text = ReadFileToString(path);
  EXPECT_THAT(text, HasSubstr("frame,marker,x_m,y_m,z_m,residual_m,cameras,filled\n"));
  EXPECT_THAT(text, HasSubstr("1,A,0.2,0.9,-0.2,,none,1\n"));
  const MarkerTrajectories back = ReadMarkersCsv(path, 100);
  EXPECT_FALSE(back.At(0, 0)->filled);
  EXPECT_TRUE(back.At(1, 0)->filled);
  EXPECT_FALSE(back.At(1, 1)->filled);
  WriteFileAtomically(path, "frame,marker,x_m,y_m,z_m,filled\n0,A,1,2,3,yes\n");
  try {
    ReadMarkersCsv(path, 100);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("line 2"));
    EXPECT_THAT(e.what(), HasSubstr("expected 0, 1 or blank"));
  }
}

TEST(MarkersCsv, FileWithoutCamerasColumnReads) {
  MarkerTrajectories markers({"A"}, 1, 100);
  markers.Set(0, 0, {{0.1, 0.9, -0.2}, std::nullopt, std::nullopt});
  const std::string path = (testing::ScratchDir("plain") / "markers.csv").string();
  WriteMarkersCsv(path, markers);
  EXPECT_EQ(ReadFileToString(path), "frame,marker,x_m,y_m,z_m\n0,A,0.1,0.9,-0.2\n");
  EXPECT_FALSE(ReadMarkersCsv(path, 100).At(0, 0)->cameras.has_value());
}

std::string MarkersCsvErrorOf(const std::string& text) {
  const std::string path = (testing::ScratchDir("bad") / "markers.csv").string();
  WriteFileAtomically(path, text);
  try {
    ReadMarkersCsv(path, 100);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MarkersCsv, DuplicateSampleNamesLine) {
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n0,A,1,2,3\n0,A,1,2,3\n"),
              HasSubstr("markers.csv:line 3: marker 'A' appears twice in frame 0"));
}

TEST(MarkersCsv, BadCameraListNamesLineAndColumn) {
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m,cameras\n0,A,1,2,3,0;x\n"),
              HasSubstr("line 2, column 'cameras': expected camera indices"));
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m,cameras\n0,A,1,2,3,-1\n"), HasSubstr("found '-1'"));
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m,cameras\n0,A,1,2,3,1;;2\n"),
              HasSubstr("found '1;;2'"));
}

TEST(MarkersCsv, NegativeFrameAndNanAreRejected) {
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n-1,A,1,2,3\n"), HasSubstr("negative frame"));
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n0,A,1,inf,3\n"),
              HasSubstr("line 2, column 'y_m'"));
}

TEST(MarkersCsv, FrameNumberFarBeyondTheRowsIsAnErrorWithoutFrameCount) {
  // One corrupt frame number would otherwise size the trajectories (2e9 frames x 2 markers, or INT_MAX + 1).
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n0,A,1,2,3\n0,B,1,2,3\n2000000000,A,1,2,3\n"),
              HasSubstr("markers.csv:line 4: frame 2000000000 leaves"));
  EXPECT_THAT(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n2147483647,A,1,2,3\n"),
              HasSubstr("line 2: frame 2147483647"));
  // Sparse but small: kept (1000 frames x 1 marker is under the 2^20-sample floor).
  EXPECT_EQ(MarkersCsvErrorOf("frame,marker,x_m,y_m,z_m\n0,A,1,2,3\n999,A,1,2,3\n"), "no error");
}

TEST(MarkersCsv, BinaryGarbageIsRejected) {
  EXPECT_THAT(MarkersCsvErrorOf(std::string("\x89PNG\r\n\x1a\n\0\0\0", 11)), HasSubstr("not a text file"));
}

}  // namespace
}  // namespace mocap
