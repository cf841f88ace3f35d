#include "calib/target_observations.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = (testing::ScratchDir("target_observations") / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(TargetObservations, ReadsCamerasInOrderOfFirstAppearance) {
  const std::string path = WriteFile("obs.csv",
                                     "frame,camera,point_id,x_px,y_px\n"
                                     "0,right,3,10.5,20\n"
                                     "0,left,3,11,21\n"
                                     "1,right,4,12,22\n");
  const TargetObservations o = ReadTargetObservationsCsv(path);
  ASSERT_EQ(o.cameras, (std::vector<std::string>{"right", "left"}));
  ASSERT_EQ(o.observations.size(), 3u);
  EXPECT_EQ(o.observations[1].camera, 1);
  EXPECT_EQ(o.observations[2].frame, 1);
  EXPECT_EQ(o.observations[2].point_id, 4);
  EXPECT_EQ(o.observations[0].pixel_px, Eigen::Vector2d(10.5, 20));
}

TEST(TargetObservations, WriteThenReadGivesTheSameObservations) {
  TargetObservations o;
  o.cameras = {"a", "b"};
  o.observations = {{0, 1, 5, {1.0 / 3, 2}}, {2, 0, 7, {-0.5, 479.25}}};
  const std::string path = (testing::ScratchDir("target_observations_round_trip") / "obs.csv").string();
  WriteTargetObservationsCsv(path, o);
  const TargetObservations back = ReadTargetObservationsCsv(path);
  EXPECT_EQ(back.cameras, (std::vector<std::string>{"b", "a"}));  // Order of first appearance.
  ASSERT_EQ(back.observations.size(), 2u);
  EXPECT_EQ(back.observations[0].pixel_px, o.observations[0].pixel_px);
  EXPECT_EQ(back.observations[1].point_id, 7);
}

TEST(TargetObservations, BadRowsNameTheFileAndLine) {
  const std::string bad_number =
      WriteFile("bad_number.csv", "frame,camera,point_id,x_px,y_px\n0,a,1,2,3\n0,a,2,x,3\n");
  EXPECT_NE(ErrorOf([&] { ReadTargetObservationsCsv(bad_number); }).find("bad_number.csv:line 3"),
            std::string::npos);
  const std::string duplicate =
      WriteFile("duplicate.csv", "frame,camera,point_id,x_px,y_px\n0,a,1,2,3\n0,a,1,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadTargetObservationsCsv(duplicate); }).find("duplicate.csv:line 3"),
            std::string::npos);
  const std::string negative = WriteFile("negative.csv", "frame,camera,point_id,x_px,y_px\n-1,a,1,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadTargetObservationsCsv(negative); }).find("negative.csv:line 2"),
            std::string::npos);
  const std::string missing = WriteFile("missing.csv", "frame,camera,x_px,y_px\n0,a,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadTargetObservationsCsv(missing); }).find("point_id"), std::string::npos);
  const std::string empty = WriteFile("header_only.csv", "frame,camera,point_id,x_px,y_px\n");
  EXPECT_NE(ErrorOf([&] { ReadTargetObservationsCsv(empty); }).find("header_only.csv"), std::string::npos);
}

TEST(CalibrationTarget, ReadsPointsAndRejectsBadRows) {
  const std::string good =
      WriteFile("object.csv", "point_id,x_m,y_m,z_m\n0,0,0,0\n1,0.1,0,0\n2,0,0.1,0\n3,0.1,0.1,0\n");
  const CalibrationTarget target = ReadCalibrationTargetCsv(good);
  EXPECT_EQ(target.points_in_target.size(), 4u);
  EXPECT_TRUE(target.IsPlanar());
  const std::string truncated = WriteFile("truncated.csv", "point_id,x_m,y_m,z_m\n0,0,0,0\n1,0.1,0\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibrationTargetCsv(truncated); }).find("truncated.csv:line 3"),
            std::string::npos);
  const std::string twice = WriteFile("twice.csv", "point_id,x_m,y_m,z_m\n0,0,0,0\n0,0.1,0,0\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibrationTargetCsv(twice); }).find("twice.csv:line 3"), std::string::npos);
  const std::string too_few = WriteFile("too_few.csv", "point_id,x_m,y_m,z_m\n0,0,0,0\n1,0.1,0,0\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibrationTargetCsv(too_few); }).find("too_few.csv"), std::string::npos);
}

}  // namespace
}  // namespace mocap
