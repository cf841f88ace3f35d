#include "core/io/take_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

Take SmallTake() {
  Take take;
  take.frame_rate_hz = 120;
  take.num_frames = 3;
  take.cameras = {"cam01", "cam02"};
  take.observations = {{0, 0, {100.125, 200.0625}, "", 1},
                       {0, 1, {0.1, 1e-7}, "LASI", 0.5},
                       {2, 1, {1919.4999999999998, 1079.3}, "", 1}};
  return take;
}

TEST(TakeIo, RoundTripIsExact) {
  const std::string dir = testing::ScratchDir("take").string();
  const Take take = SmallTake();
  WriteTake(dir, take);
  const Take back = ReadTake(dir);
  EXPECT_EQ(back.frame_rate_hz, 120);
  EXPECT_EQ(back.num_frames, 3);
  EXPECT_EQ(back.cameras, take.cameras);
  ASSERT_EQ(back.observations.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.observations[i].frame, take.observations[i].frame);
    EXPECT_EQ(back.observations[i].camera, take.observations[i].camera);
    EXPECT_EQ(back.observations[i].pixel_px, take.observations[i].pixel_px);
    EXPECT_EQ(back.observations[i].label, take.observations[i].label);
    EXPECT_EQ(back.observations[i].weight, take.observations[i].weight);
  }
}

std::string ReadError(const std::string& obs_csv) {
  const std::string dir = testing::ScratchDir("bad").string();
  WriteTake(dir, SmallTake());
  WriteFileAtomically(dir + "/obs.csv", obs_csv);
  try {
    ReadTake(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(TakeIo, UnknownCameraNamesFileAndLine) {
  const std::string message =
      ReadError("frame,camera,x_px,y_px,label,weight\n0,cam01,1,2,,1\n1,cam09,1,2,,1\n");
  EXPECT_THAT(message, HasSubstr("obs.csv:line 3"));
  EXPECT_THAT(message, HasSubstr("unknown camera 'cam09'"));
}

TEST(TakeIo, NanPixelIsRejected) {
  EXPECT_THAT(ReadError("frame,camera,x_px,y_px,label,weight\n0,cam01,nan,2,,1\n"),
              HasSubstr("line 2, column 'x_px': expected a finite number"));
}

TEST(TakeIo, GarbageNumberIsRejected) {
  EXPECT_THAT(ReadError("frame,camera,x_px,y_px,label,weight\n0,cam01,12px,2,,1\n"),
              HasSubstr("expected a finite number, found '12px'"));
}

TEST(TakeIo, TruncatedRowIsRejected) {
  EXPECT_THAT(ReadError("frame,camera,x_px,y_px,label,weight\n0,cam01,1,2,,1\n1,cam0"),
              HasSubstr("line 3: expected 6 fields, found 2"));
}

TEST(TakeIo, FrameOutsideTakeIsRejected) {
  EXPECT_THAT(ReadError("frame,camera,x_px,y_px,label,weight\n7,cam01,1,2,,1\n"),
              HasSubstr("frame 7 outside [0, 3)"));
}

TEST(TakeIo, MissingColumnIsRejected) {
  EXPECT_THAT(ReadError("frame,camera,x_px\n0,cam01,1\n"), HasSubstr("missing column 'y_px'"));
}

TEST(TakeIo, EmptyFileIsRejected) { EXPECT_THAT(ReadError(""), HasSubstr("empty file")); }

TEST(TakeIo, WeightDefaultsToOneAndCrlfIsAccepted) {
  const std::string dir = testing::ScratchDir("crlf").string();
  WriteTake(dir, SmallTake());
  WriteFileAtomically(dir + "/obs.csv", "frame,camera,x_px,y_px\r\n1,cam02,3.5,4.5\r\n");
  const Take take = ReadTake(dir);
  ASSERT_EQ(take.observations.size(), 1u);
  EXPECT_EQ(take.observations[0].weight, 1);
  EXPECT_EQ(take.observations[0].pixel_px, Eigen::Vector2d(3.5, 4.5));
}

}  // namespace
}  // namespace mocap
