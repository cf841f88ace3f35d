#include "core/io/take_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

Observation2d Blob(int camera, Eigen::Vector2d pixel, std::int32_t label, float weight) {
  Observation2d o;
  o.camera = static_cast<std::uint16_t>(camera);
  o.pixel_px = pixel;
  o.label = label;
  o.weight = weight;
  return o;
}

Take SmallTake() {
  Take take;
  take.frame_rate_hz = 120;
  take.num_frames = 3;
  take.cameras = {"cam01", "cam02"};
  take.labels = {"LASI"};
  take.observations.Add(0, Blob(0, {100.125, 200.0625}, Observation2d::kUnlabelled, 1));
  take.observations.Add(0, Blob(1, {0.1, 1e-7}, 0, 0.5f));
  take.observations.Add(2, Blob(1, {1919.4999999999998, 1079.3}, Observation2d::kUnlabelled, 0.1f));
  return take;
}

void ExpectSameObservations(const Take& a, const Take& b) {
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    const Observation2d& x = a.observations[i];
    const Observation2d& y = b.observations[i];
    EXPECT_EQ(a.observations.FrameOf(i), b.observations.FrameOf(i)) << i;
    EXPECT_EQ(x.camera, y.camera) << i;
    EXPECT_EQ(x.pixel_px, y.pixel_px) << i;
    EXPECT_EQ(a.LabelOf(x), b.LabelOf(y)) << i;
    EXPECT_EQ(x.weight, y.weight) << i;
    EXPECT_EQ(x.DiameterPx(), y.DiameterPx()) << i;
  }
}

TEST(TakeIo, RoundTripIsExact) {
  const std::string dir = testing::ScratchDir("take").string();
  const Take take = SmallTake();
  WriteTake(dir, take);
  const Take back = ReadTake(dir);
  EXPECT_EQ(back.frame_rate_hz, 120);
  EXPECT_EQ(back.num_frames, 3);
  EXPECT_EQ(back.cameras, take.cameras);
  EXPECT_TRUE(back.image_sizes.empty());
  ExpectSameObservations(take, back);
  EXPECT_EQ(back.observations.Frame(0).size(), 2u);
  EXPECT_EQ(back.observations.Frame(1).size(), 0u);
  EXPECT_EQ(back.observations.Frame(2).size(), 1u);
}

TEST(TakeIo, ImageSizesAndDiametersRoundTrip) {
  const std::string dir = testing::ScratchDir("sizes").string();
  Take take = SmallTake();
  take.image_sizes = {ImageSize{1920, 1080}, std::nullopt};
  take.observations[0].SetDiameterPx(4.123456789);  // Kept as the nearest float.
  take.observations[2].SetDiameterPx(1e-3);
  WriteTake(dir, take);
  EXPECT_THAT(ReadFileToString(dir + "/obs.csv"),
              HasSubstr("frame,camera,x_px,y_px,label,weight,diameter_px\n"));
  const Take back = ReadTake(dir);
  ASSERT_EQ(back.image_sizes.size(), 2u);
  EXPECT_EQ(back.ImageSizeOf(0), (ImageSize{1920, 1080}));
  EXPECT_FALSE(back.ImageSizeOf(1).has_value());
  ExpectSameObservations(take, back);
  EXPECT_FALSE(back.observations[1].DiameterPx().has_value());
  EXPECT_EQ(*back.observations[0].DiameterPx(), static_cast<double>(4.123456789f));
}

TEST(TakeIo, FileWithoutDiameterColumnOrImageSizesReads) {
  const std::string dir = testing::ScratchDir("old").string();
  WriteTake(dir, SmallTake());
  EXPECT_THAT(ReadFileToString(dir + "/obs.csv"), HasSubstr("frame,camera,x_px,y_px,label,weight\n"));
  EXPECT_THAT(ReadFileToString(dir + "/take.json"), Not(HasSubstr("image_size_px")));
  const Take back = ReadTake(dir);
  for (const Observation2d& o : back.observations) EXPECT_FALSE(o.DiameterPx().has_value());
  EXPECT_TRUE(back.image_sizes.empty());
}

TEST(TakeIo, RowsInAnyOrderAreGroupedByFrameAndSortedByCamera) {
  const std::string dir = testing::ScratchDir("unsorted").string();
  WriteTake(dir, SmallTake());
  WriteFileAtomically(dir + "/obs.csv",
                      "frame,camera,x_px,y_px,label,weight\n2,cam02,1,1,A,1\n0,cam02,2,2,B,1\n"
                      "2,cam01,3,3,A,1\n0,cam01,4,4,,1\n2,cam02,5,5,,1\n");
  const Take take = ReadTake(dir);
  ASSERT_EQ(take.NumObservations(), 5);
  EXPECT_EQ(take.labels, (std::vector<std::string>{"A", "B"}));
  std::vector<double> xs;
  for (const Observation2d& o : take.observations) xs.push_back(o.pixel_px.x());
  EXPECT_EQ(xs, (std::vector<double>{4, 2, 3, 1, 5}));  // Frame 0 by camera, then frame 2, stable.
  EXPECT_EQ(take.observations.FrameOf(2), 2);
  EXPECT_EQ(take.LabelOf(take.observations[3]), "A");
}

TEST(TakeIo, BadDiameterIsRejected) {
  const std::string dir = testing::ScratchDir("diameter").string();
  WriteTake(dir, SmallTake());
  WriteFileAtomically(dir + "/obs.csv",
                      "frame,camera,x_px,y_px,label,weight,diameter_px\n0,cam01,1,2,,1,0\n");
  try {
    ReadTake(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("line 2, column 'diameter_px': blob diameter must be positive"));
  }
}

std::string TakeJsonError(const nlohmann::json& json) {
  const std::string dir = testing::ScratchDir("json").string();
  WriteTake(dir, SmallTake());
  WriteFileAtomically(dir + "/take.json", json.dump());
  try {
    ReadTake(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(TakeIo, ImageSizeOfAnUnlistedCameraNamesIt) {
  const nlohmann::json json = {{"format", "mocap-take/1"},
                               {"frame_rate_hz", 120},
                               {"num_frames", 3},
                               {"cameras", {"cam01", "cam02"}},
                               {"image_size_px", {{"cam07", {640, 480}}}}};
  const std::string message = TakeJsonError(json);
  EXPECT_THAT(message, HasSubstr("image_size_px.cam07"));
  EXPECT_THAT(message, HasSubstr("'cam07', which the take does not list"));
}

TEST(TakeIo, BadImageSizeIsRejected) {
  nlohmann::json json = {{"format", "mocap-take/1"},
                         {"frame_rate_hz", 120},
                         {"num_frames", 3},
                         {"cameras", {"cam01", "cam02"}},
                         {"image_size_px", {{"cam02", {640, 0}}}}};
  EXPECT_THAT(TakeJsonError(json), HasSubstr("expected [width, height], both positive"));
  json["image_size_px"] = {{"cam02", {640}}};
  EXPECT_THAT(TakeJsonError(json), HasSubstr("image_size_px.cam02"));
}

TEST(TakeIo, CameraListedTwiceIsRejected) {
  const nlohmann::json json = {
      {"format", "mocap-take/1"}, {"frame_rate_hz", 120}, {"num_frames", 3}, {"cameras", {"cam01", "cam01"}}};
  EXPECT_THAT(TakeJsonError(json), HasSubstr("camera 'cam01' listed twice"));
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
