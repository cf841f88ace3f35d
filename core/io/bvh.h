// core/io/bvh.h — Biovision hierarchy (BVH) files: read onto the core kinematic chain and Motion, and write.
//
// Format: HIERARCHY with one ROOT, nested JOINTs and End Sites, each with an OFFSET (x y z, in the parent's
// frame) and CHANNELS (any subset and order of Xposition Yposition Zposition Xrotation Yrotation Zrotation;
// rotations in degrees); then MOTION, "Frames: N", "Frame Time: T" (seconds) and N lines of channel values in
// hierarchy order.
//
// Mapping onto the core chain (kinematic_model.h), one model joint per ROOT/JOINT, in file order (parents
// first):
// - Rest frames are world-aligned: rest_rotation = identity, offset_in_parent = OFFSET x length_to_m.
// - A joint's local rotation is its rotation channels composed in the order the file lists them, each about
//   the joint's own (intrinsic) axes: "CHANNELS 3 Zrotation Xrotation Yrotation" gives q = Rz(z) * Rx(x) *
//   Ry(y).
// - The root is kFree; its position in the world is (ROOT OFFSET + position channels) x length_to_m (absent
//   position channels count as 0). Position channels on other joints are not representable on the chain:
//   mocap::Error.
// - Joints with rotation channels are kBall; joints without channels kFixed. End Sites become kFixed joints
//   named "<parent>_end" ("<parent>_end2", ... when a joint has several).
// - Frame rate = 1 / Frame Time; a rate within 1e-4 (relative) of an integer is taken as that integer,
//   because files print the frame time with few digits (CMU: ".0083333" is 120 Hz).
//
// Units: BVH has no unit field. The default, length_to_m = 0.0254 / 0.45 = 0.056444, is the unit of CMU's
// BVH conversions (and of their ASF/AMC): in 131_01.bvh the hips stand 16.9 units above the floor and the
// thigh is 7.3 units long, which is 0.95 m and 0.41 m in that unit (centimetres would give a 0.17 m hip
// height). The writer uses the same default, so the project's own BVH files read back unchanged; pass 0.01
// for centimetre files, 1 for metres.
//
// Errors: mocap::Error "FILE:line N: ..." for a bad keyword, a missing brace, a bad number, too few or too
// many frame values, a frame count that the file's size cannot hold, duplicate joint names, joints nested
// more than 1000 levels deep.
#pragma once

#include <string>

#include "core/io/motion_file.h"

namespace mocap {

inline constexpr double kCmuLengthToM = 0.0254 / 0.45;  // CMU's unit: inches / 0.45, 0.056444 m.

struct BvhReadOptions {
  double length_to_m = kCmuLengthToM;  // Metres per file length unit.
};

struct BvhWriteOptions {
  double length_to_m = kCmuLengthToM;  // Metres per file length unit (file values = metres / length_to_m).
};

MotionFile ReadBvh(const std::string& path, const BvhReadOptions& options = {});
// Parses text as if it were the file `source_name` (tests, in-memory data).
MotionFile ParseBvh(const std::string& source_name, const std::string& text,
                    const BvhReadOptions& options = {});

// Writes the model and motion (motion.JointNames() must equal model.JointNames(): checked) atomically.
// Joints are written depth first from the root. The root gets OFFSET 0 and 6 channels (Xposition Yposition
// Zposition Zrotation Yrotation Xrotation); every other joint its offset_in_parent and 3 rotation channels
// Zrotation Yrotation Xrotation, except kFixed leaves, which become End Sites. A model whose rest rotations
// are not the identity is written with its joint frames kept: the channels hold rest_rotation * q, so forward
// kinematics of the written file equals that of the model (the BVH rest pose is then not the model's rest
// pose). Angles are written in degrees with the shortest text that reads back to the same double, so a round
// trip is exact up to the degree/radian conversion and the Euler decomposition (about 1e-12 rad).
void WriteBvh(const std::string& path, const KinematicModel& model, const Motion& motion,
              const BvhWriteOptions& options = {});
std::string FormatBvh(const KinematicModel& model, const Motion& motion, const BvhWriteOptions& options = {});

}  // namespace mocap
