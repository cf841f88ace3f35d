#include "reconstruct/robust_triangulation.h"

#include <random>

#include <gtest/gtest.h>

#include "tests/reconstruct/ring_rig.h"

namespace mocap {
namespace {

std::vector<TriangulationView> ViewsOf(const CameraRig& rig, const Eigen::Vector3d& point) {
  std::vector<TriangulationView> views;
  for (const Camera& c : rig.cameras) views.push_back(*TriangulationViewOf(c, *c.Project(point)));
  return views;
}

TEST(RobustTriangulation, DropsTheViewThatDisagreesAndKeepsTheRest) {
  const CameraRig rig = testing::RingRig(6);
  const Eigen::Vector3d point(0.2, 1.0, -0.3);
  std::vector<TriangulationView> views = ViewsOf(rig, point);
  views[3].normalized_xy.x() += 6.0 / views[3].pixels_per_unit.x();  // A neighbour's blob, 6 px off.
  const auto t = TriangulateRobustly(views, RobustTriangulationOptions{});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->views, (std::vector<int>{0, 1, 2, 4, 5}));
  EXPECT_LT((t->point_in_world - point).norm(), 1e-9);
  EXPECT_LT(t->rms_reprojection_px, 1e-6);
  EXPECT_LT(t->residual_m, 1e-9);
  EXPECT_FALSE(t->near_parallel);
}

TEST(RobustTriangulation, ResidualIsTheRaysDistanceFromThePoint) {
  const CameraRig rig = testing::RingRig(4);
  const Eigen::Vector3d point(0, 1.5, 0);
  std::vector<TriangulationView> views = ViewsOf(rig, point);
  // Every ray turned 0.3 px to its camera's right: around the ring the rays swirl past the centre, where the
  // point stays by symmetry, each passing 0.3 px * 4 m / 1400 px = 0.86 mm from it.
  for (TriangulationView& v : views) v.normalized_xy.x() += 0.3 / v.pixels_per_unit.x();
  const auto t = TriangulateRobustly(views, RobustTriangulationOptions{});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->views.size(), 4u);
  EXPECT_LT((t->point_in_world - point).norm(), 1e-9);
  EXPECT_NEAR(t->residual_m, 0.3 * 4.0 / 1400, 1e-3 * 0.3 * 4.0 / 1400);
}

TEST(RobustTriangulation, TwoOppositeOrCloseCamerasGiveNoPoint) {
  const CameraRig rig = testing::RingRig(8);
  const Eigen::Vector3d point(0, 1.5, 0);  // On the line between opposite cameras 0 and 4.
  const std::vector<TriangulationView> all = ViewsOf(rig, point);
  const TriangulationView opposite[] = {all[0], all[4]};
  EXPECT_FALSE(TriangulateRobustly(opposite, RobustTriangulationOptions{}));
  const TriangulationView neighbours[] = {all[0], all[1]};  // 45 degrees apart.
  EXPECT_TRUE(TriangulateRobustly(neighbours, RobustTriangulationOptions{}));
}

TEST(RobustTriangulation, TooFewAgreeingViewsGiveNoPoint) {
  const CameraRig rig = testing::RingRig(3);
  std::vector<TriangulationView> views = ViewsOf(rig, Eigen::Vector3d(0, 1, 0));
  views[0].normalized_xy.x() += 0.01;
  views[1].normalized_xy.y() -= 0.01;
  RobustTriangulationOptions options;
  options.min_views = 3;
  EXPECT_FALSE(TriangulateRobustly(views, options));
}

}  // namespace
}  // namespace mocap
