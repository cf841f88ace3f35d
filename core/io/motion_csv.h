// core/io/motion_csv.h — joint motion as the guide's CSV pair: angles.csv (frame,joint,qw,qx,qy,qz: every
// joint's local rotation, child relative to parent in the model's rest frame; the root's is its world
// orientation) and root.csv (frame,x_m,y_m,z_m: the root position in the world, metres). Frames from 0. The
// files store no frame rate: the reader takes it.
#pragma once

#include <string>
#include <vector>

#include "core/euler_angles.h"
#include "core/motion.h"

namespace mocap {

// Writes both files atomically; shortest round-trip number text, so a round trip is exact.
void WriteMotionCsv(const std::string& angles_path, const std::string& root_path, const Motion& motion);

// Joints are `joint_names` in that order (a model's JointNames()); frames = one past the largest frame in
// root.csv. Every frame needs a root row and a row for every joint; quaternions are normalised (a norm off 1
// by more than 1e-3 is an error). Errors (mocap::Error "FILE:line N: ...") for an unknown joint, a row twice,
// a missing row, a bad number, a negative frame.
// euler_angles.csv: frame,joint,order,angle1_deg,angle2_deg,angle3_deg, every joint's local rotation as
// Cardan angles (core/euler_angles.h) in order_of_joint[j] (one per joint), degrees. Written atomically.
void WriteEulerAnglesCsv(const std::string& path, const Motion& motion,
                         const std::vector<EulerOrder>& order_of_joint);

Motion ReadMotionCsv(const std::string& angles_path, const std::string& root_path,
                     const std::vector<std::string>& joint_names, double frame_rate_hz);

}  // namespace mocap
