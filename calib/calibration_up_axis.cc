#include "calib/calibration_up_axis.h"

namespace mocap {

namespace {

// cam_from_new = cam_from_old * old_from_new, old_from_new = new_from_old^T (a rotation, no translation).
CameraRig ReexpressWorld(const CameraRig& rig, const Eigen::Matrix3d& new_from_old) {
  CameraRig out = rig;
  for (Camera& camera : out.cameras) {
    const Eigen::Matrix3d r = camera.cam_from_world.RotationMatrix() * new_from_old.transpose();
    camera.cam_from_world = Rigid3d::FromMatrix(r, camera.cam_from_world.translation);
  }
  return out;
}

}  // namespace

const char* UpAxisName(UpAxis axis) { return axis == UpAxis::kZ ? "z" : "y"; }

std::optional<UpAxis> UpAxisFromName(std::string_view name) {
  if (name == "y") return UpAxis::kY;
  if (name == "z") return UpAxis::kZ;
  return std::nullopt;
}

Eigen::Matrix3d YUpFromFileWorld(UpAxis file_up) {
  if (file_up == UpAxis::kY) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d r;
  r << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;  // (x, y, z) -> (x, z, -y).
  return r;
}

CameraRig RigInYUpWorld(const CameraRig& rig_in_file_world, UpAxis file_up) {
  return ReexpressWorld(rig_in_file_world, YUpFromFileWorld(file_up));
}

CameraRig RigInFileWorld(const CameraRig& rig_in_y_up_world, UpAxis file_up) {
  return ReexpressWorld(rig_in_y_up_world, YUpFromFileWorld(file_up).transpose());
}

}  // namespace mocap
