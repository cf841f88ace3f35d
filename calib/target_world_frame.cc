#include "calib/target_world_frame.h"

#include <Eigen/Core>

#include "core/error.h"

namespace mocap {

TargetWorldFrame WorldFrameFromTargetOnFloor(const CameraRig& rig, const Rigid3d& rig_from_target) {
  MOCAP_CHECK(rig.NumCameras() > 0, "WorldFrameFromTargetOnFloor: a rig without cameras");
  const Rigid3d target_from_rig = rig_from_target.Inverse();
  std::vector<double> heights;  // Of the camera centres along the target's z axis.
  int above = 0;
  for (const Camera& c : rig.cameras) {
    heights.push_back((target_from_rig * c.CentreInWorld()).z());
    above += heights.back() > 0;
  }
  const double up = 2 * above >= rig.NumCameras() ? 1 : -1;  // World y along +z or -z of the target.
  TargetWorldFrame frame;
  for (int k = 0; k < rig.NumCameras(); ++k)
    if (heights[k] * up <= 0)
      frame.warnings.push_back("camera '" + rig.cameras[k].name + "' is " + std::to_string(-heights[k] * up) +
                               " m below the floor the target sets");
  // World axes in target coordinates: x = x_t, y = up z_t, z = x cross y = -up y_t.
  Eigen::Matrix3d world_from_target;
  world_from_target << 1, 0, 0,  //
      0, 0, up,                  //
      0, -up, 0;
  frame.world_from_rig = Rigid3d::FromMatrix(world_from_target, Eigen::Vector3d::Zero()) * target_from_rig;
  return frame;
}

}  // namespace mocap
