// core/io/asf_amc.h — Acclaim skeleton (ASF) and motion (AMC) files, read onto the core kinematic chain and
// Motion.
//
// ASF: ":units" (length L, angle deg|rad), ":root" (order of the AMC root values, axis order, position,
// orientation), ":bonedata" (per bone: name, direction (unit, world frame at rest), length, axis a b c ORDER,
// dof (any of rx ry rz; tx ty tz l are not supported), limits), ":hierarchy" (parent child...). AMC: optional
// ":FULLY-SPECIFIED", ":DEGREES" or ":RADIANS", then per frame its number and one line per bone: name and the
// bone's dof values in dof order. LF, CRLF or CR line endings; '#' starts a comment line.
//
// Acclaim's definition: a point v of bone b maps to its parent as v L, L = C^-1 M C B (row vectors), with C
// the bone's axis rotation, M the AMC rotation and B the translation to the bone's start (the parent's end:
// parent direction x parent length; the root's children start at the root). Rotations are composed in the
// listed order, the first applied first: axis "XYZ" is C = Rz(c) Ry(b) Rx(a) (column vectors), dof "rx ry rz"
// is M = Rz(rz) Ry(ry) Rx(rx), and the root's M follows the order of its R* entries in `order`, its C comes
// from `orientation` in `axis` order.
//
// Mapping onto the chain (world-aligned rest frames, rest_rotation = identity), in depth-first order from the
// root:
// - joint "root" (kFree) at the AMC root position; its local rotation is C M C^-1 of the root.
// - one joint per bone, named after it, at the bone's start, with offset_in_parent = parent direction x
//   parent length (zero for the root's children) and local rotation q = C M C^-1 (in column-vector form;
//   this is exactly Acclaim's C^-1 M C in row-vector form). Bones with 3 dof are kBall; 1 dof kHinge about
//   C * e_axis; 2 dof kUniversal about the axes of the later and then the earlier dof (q = R_later
//   R_earlier), with limits in radians; no dof kFixed. Limits of 3-dof bones are Euler-angle limits and not
//   kept (kBall limits bound a rotation vector).
// - one kFixed joint "<bone>_end" at the end of every bone without children (direction x length), so forward
//   kinematics gives every point of the Acclaim skeleton.
// Lengths: metres = value x length_to_m; by default length_to_m = 0.0254 / L, the Acclaim/Vicon convention in
// which the file's lengths are inches scaled by L (CMU: L = 0.45, 0.056444 m per unit). Angles in the ASF
// follow its "angle" unit; AMC angles follow ":DEGREES"/":RADIANS", else the ASF's angle unit.
//
// Errors: mocap::Error "FILE:line N: ..." for unknown sections or keywords, bad numbers, a bone missing from
// the hierarchy or listed twice, an AMC bone the ASF lacks, a wrong number of values, a frame number out of
// sequence.
#pragma once

#include <string>

#include "core/io/motion_file.h"

namespace mocap {

struct AsfReadOptions {
  double length_to_m = 0;          // Metres per ASF length unit; 0: 0.0254 / (the ASF's ":units length").
  double amc_frame_rate_hz = 120;  // AMC files store no rate; CMU's captures are 120 Hz.
};

// The skeleton with a one-frame rest motion (root at the ASF's root position, every rotation the identity).
MotionFile ReadAsf(const std::string& asf_path, const AsfReadOptions& options = {});
MotionFile ReadAsfAmc(const std::string& asf_path, const std::string& amc_path,
                      const AsfReadOptions& options = {});
// In-memory forms (the names stand for the files in error messages).
MotionFile ParseAsf(const std::string& asf_name, const std::string& asf_text,
                    const AsfReadOptions& options = {});
MotionFile ParseAsfAmc(const std::string& asf_name, const std::string& asf_text, const std::string& amc_name,
                       const std::string& amc_text, const AsfReadOptions& options = {});

}  // namespace mocap
