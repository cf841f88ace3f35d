// core/camera_mapping.h — which rig camera each camera of a take is. A take lists its cameras in its own
// order (Observation2d::camera indexes Take::cameras); the rig has its own; they meet by name, here only.
#pragma once

#include <string>
#include <vector>

#include "core/camera_rig.h"

namespace mocap {

// What to do with rig cameras the take does not list (a camera that did not record).
enum class MissingRigCameras { kError, kAllow };

struct CameraMapping {
  std::vector<int> rig_from_take;  // rig_from_take[take camera] = rig camera.
  std::vector<int> take_from_rig;  // take_from_rig[rig camera] = take camera, -1 when the take lacks it.
};

// Maps a take's camera names onto the rig's. Throws mocap::Error naming every take camera the rig does not
// have ("unknown") and, with MissingRigCameras::kError, every rig camera the take does not list
// ("missing"); `take_name` (e.g. the take folder) starts the message.
CameraMapping MapTakeOntoRig(const std::vector<std::string>& take_cameras, const CameraRig& rig,
                             const std::string& take_name,
                             MissingRigCameras missing = MissingRigCameras::kError);

}  // namespace mocap
