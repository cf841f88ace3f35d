#include "core/observation.h"

#include <gtest/gtest.h>

namespace mocap {
namespace {

Observation2d At(double x, int camera = 0) {
  Observation2d o;
  o.pixel_px = {x, 0};
  o.camera = static_cast<std::uint16_t>(camera);
  return o;
}

std::vector<double> Xs(std::span<const Observation2d> observations) {
  std::vector<double> xs;
  for (const Observation2d& o : observations) xs.push_back(o.pixel_px.x());
  return xs;
}

TEST(ObservationsByFrame, FramesAreSpansWithEmptyFramesBetween) {
  ObservationsByFrame table;
  table.Add(1, At(10));
  table.Add(1, At(11));
  table.Add(4, At(40));
  EXPECT_EQ(table.size(), 3u);
  EXPECT_EQ(table.NumIndexedFrames(), 5);
  EXPECT_TRUE(table.Frame(0).empty());
  EXPECT_EQ(Xs(table.Frame(1)), (std::vector<double>{10, 11}));
  EXPECT_TRUE(table.Frame(2).empty());
  EXPECT_EQ(Xs(table.Frame(4)), (std::vector<double>{40}));
  EXPECT_TRUE(table.Frame(9).empty());
  EXPECT_EQ(table.FrameOf(0), 1);
  EXPECT_EQ(table.FrameOf(1), 1);
  EXPECT_EQ(table.FrameOf(2), 4);
  EXPECT_EQ(table.FrameBegin(4), 2u);
  EXPECT_EQ(table.FrameBegin(9), 3u);
  EXPECT_THROW(table.Add(3, At(30)), std::invalid_argument);
  EXPECT_THROW(table.Frame(-1), std::invalid_argument);
}

TEST(ObservationsByFrame, GroupingKeepsTheOrderWithinAFrame) {
  const std::vector<int> frames = {3, 0, 3, 1, 0};
  const ObservationsByFrame table(frames, {At(1), At(2), At(3), At(4), At(5)});
  EXPECT_EQ(Xs(table.Frame(0)), (std::vector<double>{2, 5}));
  EXPECT_EQ(Xs(table.Frame(1)), (std::vector<double>{4}));
  EXPECT_TRUE(table.Frame(2).empty());
  EXPECT_EQ(Xs(table.Frame(3)), (std::vector<double>{1, 3}));
  const std::vector<int> ordered = {0, 0, 2};
  const ObservationsByFrame in_order(ordered, {At(1), At(2), At(3)});
  EXPECT_EQ(Xs(in_order.Frame(2)), (std::vector<double>{3}));
}

TEST(Take, SortsByCameraWithinEachFrame) {
  Take take;
  take.frame_rate_hz = 60;
  take.num_frames = 2;
  take.cameras = {"a", "b", "c"};
  take.observations.Add(0, At(1, 2));
  take.observations.Add(0, At(2, 0));
  take.observations.Add(0, At(3, 2));
  take.observations.Add(1, At(4, 1));
  take.SortObservations();
  EXPECT_EQ(Xs(take.observations.Frame(0)), (std::vector<double>{2, 1, 3}));
  take.Check();
}

TEST(Take, LabelsAreATable) {
  Take take;
  EXPECT_EQ(take.AddLabel("LASI"), 0);
  EXPECT_EQ(take.AddLabel("RASI"), 1);
  EXPECT_EQ(take.AddLabel("LASI"), 0);
  Observation2d o;
  EXPECT_EQ(take.LabelOf(o), "");
  o.label = 1;
  EXPECT_EQ(take.LabelOf(o), "RASI");
}

TEST(Take, CheckRejectsBadIndicesAndValues) {
  Take take;
  take.frame_rate_hz = 60;
  take.num_frames = 1;
  take.cameras = {"a"};
  take.observations.Add(0, At(1, 0));
  take.Check();
  Take bad_camera = take;
  bad_camera.observations[0].camera = 1;
  EXPECT_THROW(bad_camera.Check(), std::invalid_argument);
  Take bad_label = take;
  bad_label.observations[0].label = 0;
  EXPECT_THROW(bad_label.Check(), std::invalid_argument);
  Take bad_frame = take;
  bad_frame.observations.Add(1, At(2));
  EXPECT_THROW(bad_frame.Check(), std::invalid_argument);
  Take bad_diameter = take;
  bad_diameter.observations[0].SetDiameterPx(0);
  EXPECT_THROW(bad_diameter.Check(), std::invalid_argument);
  Take bad_sizes = take;
  bad_sizes.image_sizes = {ImageSize{0, 480}};
  EXPECT_THROW(bad_sizes.Check(), std::invalid_argument);
  Take twice = take;
  twice.cameras = {"a", "a"};
  EXPECT_THROW(twice.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
