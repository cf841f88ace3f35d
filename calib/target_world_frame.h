// calib/target_world_frame.h — the world frame of a rig calibrated with a target (calib/target_calibration.h)
// from one frame in which the target lies flat on the floor, as camera labs set it when they have no L-frame
// (anipose and caliscope take the origin from a board's view): origin at the target's own origin (a
// chessboard's first inner corner), x along the target's x axis, y up, the floor in the target's plane (the
// guide's world: right-handed, Y up, floor = the x-z plane), so that the calibration needs no alignment later.
//
// Up is the side of the target's plane the cameras are on: the target's z axis or its opposite, whichever
// has more of the rig's camera centres on its positive side (a warning names any on the other).
#pragma once

#include <string>
#include <vector>

#include "core/camera_rig.h"
#include "core/rigid3.h"

namespace mocap {

struct TargetWorldFrame {
  Rigid3d world_from_rig;  // Maps the calibration's frame (its first camera's) to the floor's world.
  std::vector<std::string> warnings;  // Cameras below the floor, by name.
};

// rig_from_target: the target's pose in the frame that sets the world (TargetCalibration::world_from_target
// of that frame); rig: the calibrated rig, in the same frame.
TargetWorldFrame WorldFrameFromTargetOnFloor(const CameraRig& rig, const Rigid3d& rig_from_target);

}  // namespace mocap
