// core/io/motion_file.h — skeleton motion files (BVH, ASF/AMC) read onto the core kinematic chain and Motion.
//
// Every reader builds a KinematicModel whose joint rest frames are world-aligned (rest_rotation = identity):
// at the rest pose every joint frame is parallel to the world frame, so a joint's local rotation is directly
// the rotation the file stores for it (see bvh.h and asf_amc.h for the exact mapping of each format). Lengths
// become metres, angles radians; Y is up in both formats, as in the project. Points with no rotation of their
// own (BVH End Sites, the ends of ASF leaf bones) become kFixed joints named "<parent>_end", so that forward
// kinematics (core/forward_kinematics.h) gives their positions as well.
#pragma once

#include <string>

#include "core/kinematic_model.h"
#include "core/motion.h"

namespace mocap {

struct MotionFile {
  KinematicModel model;
  Motion motion;  // Joints are model.JointNames(), in order.
};

// By extension (case-insensitive):
//   .bvh  ReadBvh with default options (core/io/bvh.h; lengths in CMU units, x 0.056444 = metres).
//   .amc  ReadAsfAmc(skeleton_path, path); an empty skeleton_path means the single .asf file in the AMC's
//   folder
//         (none or several: mocap::Error).
//   .asf  the skeleton alone, with a one-frame rest motion (ReadAsf).
// Throws mocap::Error naming the file and the line for bad input, or an unknown extension.
MotionFile ReadMotionFile(const std::string& path, const std::string& skeleton_path = "");

}  // namespace mocap
