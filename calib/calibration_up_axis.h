// calib/calibration_up_axis.h — the up axis of a calibration file's world, and the explicit change of world
// axes that importers and exporters make (guide, section 3: our world is Y up; Z-up data is converted
// explicitly, never silently).
//
// Neither Qualisys QTM (.qca.txt) nor the TOML of anipose, Pose2Sim and caliscope records its up axis. QTM
// labs and Pose2Sim are usually Z up (Pose2Sim re-orders its TRC output to Y up; its TOML stays Z up);
// anipose's world is whatever the calibration board defined. So the caller says which axis is up
// (`mocap import-calib --up z`); the default kY keeps the file's axes unchanged.
//
// The change of axes for Z up is the one `mocap convert --up z` applies to markers and motion, so that a rig
// and the markers of the same lab agree: y_up_from_z_up maps (x, y, z) -> (x, z, -y), a rotation of -90
// degrees about x. (Pose2Sim re-orders its TRC differently, TRC(X, Y, Z) = world(Y, Z, X): also Y up, but a
// quarter turn about the vertical from ours.) It is a signed permutation of the axes: it adds no rounding of
// its own (a round trip through a rig's quaternions stays within 1e-15).
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "core/camera_rig.h"

namespace mocap {

enum class UpAxis { kY, kZ };

const char* UpAxisName(UpAxis axis);                          // "y", "z".
std::optional<UpAxis> UpAxisFromName(std::string_view name);  // std::nullopt for another name.

// Rotation taking coordinates in a world with `file_up` up to our Y-up world (identity for kY).
Eigen::Matrix3d YUpFromFileWorld(UpAxis file_up);

// The rig with its world re-expressed: from a file world with `file_up` up to our Y-up world, and back.
// Only cam_from_world changes (cam_from_y_up = cam_from_file * file_from_y_up); intrinsics stay.
CameraRig RigInYUpWorld(const CameraRig& rig_in_file_world, UpAxis file_up);
CameraRig RigInFileWorld(const CameraRig& rig_in_y_up_world, UpAxis file_up);

}  // namespace mocap
