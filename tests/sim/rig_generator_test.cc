#include "sim/rig_generator.h"

#include <gtest/gtest.h>

namespace mocap::sim {
namespace {

TEST(RigGenerator, CamerasOnTwoRingsAimAtTheCentre) {
  RigOptions options;
  options.aim_jitter_m = 0;
  const CameraRig rig = GenerateRig(options, 3);
  ASSERT_EQ(rig.NumCameras(), 12);
  int high = 0;
  for (const Camera& c : rig.cameras) {
    const Eigen::Vector3d centre = c.CentreInWorld();
    high += std::abs(centre.y() - 2.6) < 1e-9;
    // The aim point is on the optical axis: it projects to the principal point, up to distortion (zero on
    // axis).
    const Eigen::Vector2d p = *c.Project(options.aim_point_m);
    EXPECT_LT((p - Eigen::Vector2d(c.cx_px(), c.cy_px())).norm(), 1e-6) << c.name;
    EXPECT_GE(c.fx_px(), 1300);
    EXPECT_LE(c.fx_px(), 1500);
    EXPECT_LE(c.distortion().k1, -0.02);
    // Up in the world is up in the image (y down): a point above the aim point has a smaller v.
    EXPECT_LT(c.Project(options.aim_point_m + Eigen::Vector3d(0, 0.5, 0))->y(), p.y());
  }
  EXPECT_EQ(high, 6);
  EXPECT_EQ(rig.cameras[0].name, "cam01");
  EXPECT_EQ(rig.cameras[11].name, "cam12");
}

TEST(RigGenerator, SameSeedSameRig) {
  const CameraRig a = GenerateRig({}, 9), b = GenerateRig({}, 9), c = GenerateRig({}, 10);
  EXPECT_EQ(a.cameras[4].fx_px(), b.cameras[4].fx_px());
  EXPECT_EQ(a.cameras[4].cam_from_world.translation, b.cameras[4].cam_from_world.translation);
  EXPECT_NE(a.cameras[4].fx_px(), c.cameras[4].fx_px());
}

TEST(RigGenerator, WarnsAboutACameraInsideTheVolumeLookingAway) {
  RigOptions options;
  options.num_cameras = 2;
  CameraRig rig = GenerateRig(options, 1);
  EXPECT_TRUE(RigWarnings(rig, {-2, 0, -2}, {2, 2, 2}).empty());
  rig.cameras[0].cam_from_world = LookAt({0, 1, 6}, {0, 1, 12});  // Outside, facing away.
  rig.cameras[1].cam_from_world = LookAt({0, 1, 1}, {0, 1, 6});   // Inside, facing out.
  const auto warnings = RigWarnings(rig, {-2, 0, -2}, {2, 2, 2});
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("cam01 sees no part"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("cam02 is inside"), std::string::npos) << warnings[1];
}

TEST(RigGenerator, RejectsImpossibleOptions) {
  RigOptions options;
  options.num_cameras = 0;
  EXPECT_THROW(GenerateRig(options, 1), std::invalid_argument);
  options = {};
  options.rings = {{-1, 2, 1}};
  EXPECT_THROW(GenerateRig(options, 1), std::invalid_argument);
  EXPECT_THROW(LookAt({0, 0, 0}, {0, 1, 0}), std::invalid_argument);  // Straight up.
}

}  // namespace
}  // namespace mocap::sim
