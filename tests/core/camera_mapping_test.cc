#include "core/camera_mapping.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/take_io.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Three cameras with distinct focal lengths, so that a wrong mapping projects visibly elsewhere.
CameraRig ThreeCameras() {
  CameraRig rig;
  for (int i = 0; i < 3; ++i) {
    Camera c;
    c.name = "cam0" + std::to_string(i + 1);
    c.width_px = 640;
    c.height_px = 480;
    c.fx_px() = c.fy_px() = 500 + 100 * i;
    c.cx_px() = 319.5;
    c.cy_px() = 239.5;
    c.cam_from_world = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.2 * i, 0, 3));
    rig.cameras.push_back(c);
  }
  return rig;
}

std::string ErrorOf(const std::vector<std::string>& take_cameras,
                    MissingRigCameras missing = MissingRigCameras::kError) {
  try {
    MapTakeOntoRig(take_cameras, ThreeCameras(), "takes/walk", missing);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// A take whose cameras are listed in another order than the rig's: each blob is the projection of the same
// point by the rig camera of its name, so only the mapping by name reproduces the pixels.
TEST(CameraMapping, TakeWithCamerasInAnotherOrderMapsByName) {
  const CameraRig rig = ThreeCameras();
  const Eigen::Vector3d point(0.1, -0.2, 0.5);
  Take take;
  take.frame_rate_hz = 100;
  take.num_frames = 1;
  take.cameras = {"cam03", "cam01", "cam02"};
  for (int t = 0; t < 3; ++t) {
    Observation2d o;
    o.camera = static_cast<std::uint16_t>(t);
    o.pixel_px = *rig.cameras[*rig.IndexOf(take.cameras[t])].Project(point);
    take.observations.Add(0, o);
  }
  const std::string dir = testing::ScratchDir("reordered").string();
  WriteTake(dir, take);
  const Take back = ReadTake(dir);
  ASSERT_EQ(back.cameras, take.cameras);
  const CameraMapping mapping = MapTakeOntoRig(back.cameras, rig, dir);
  EXPECT_EQ(mapping.rig_from_take, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(mapping.take_from_rig, (std::vector<int>{1, 2, 0}));
  int compared = 0;
  for (const Observation2d& o : back.observations.Frame(0)) {
    const Camera& camera = rig.cameras[mapping.rig_from_take[o.camera]];
    EXPECT_EQ(*camera.Project(point), o.pixel_px) << camera.name;
    // The take's index used as a rig index would be another camera, which sees the point elsewhere.
    EXPECT_GT((*rig.cameras[o.camera].Project(point) - o.pixel_px).norm(), 1.0) << camera.name;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

TEST(CameraMapping, UnknownCamerasAreNamed) {
  const std::string message = ErrorOf({"cam01", "cam09", "cam02", "cam03", "side"});
  EXPECT_THAT(message, HasSubstr("takes/walk: unknown cameras (not in the rig): 'cam09', 'side'"));
  EXPECT_THAT(message, Not(HasSubstr("missing")));
}

TEST(CameraMapping, MissingRigCamerasAreNamedUnlessAllowed) {
  EXPECT_THAT(ErrorOf({"cam02"}),
              HasSubstr("missing cameras (in the rig, not in the take): 'cam01', 'cam03'"));
  const CameraMapping mapping = MapTakeOntoRig({"cam02"}, ThreeCameras(), "t", MissingRigCameras::kAllow);
  EXPECT_EQ(mapping.rig_from_take, (std::vector<int>{1}));
  EXPECT_EQ(mapping.take_from_rig, (std::vector<int>{-1, 0, -1}));
}

TEST(CameraMapping, UnknownAndMissingTogether) {
  const std::string message = ErrorOf({"cam01", "cam02", "cam04"});
  EXPECT_THAT(message, HasSubstr("unknown cameras (not in the rig): 'cam04'"));
  EXPECT_THAT(message, HasSubstr("missing cameras (in the rig, not in the take): 'cam03'"));
}

}  // namespace
}  // namespace mocap
