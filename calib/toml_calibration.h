// calib/toml_calibration.h — the camera calibration TOML of anipose, Pose2Sim and caliscope, read and
// written (toml++).
//
// One table per camera, plus an optional [metadata] table that is skipped on reading:
//   [cam_01]
//   name = "cam_01"                       optional: the table's key names the camera when it is absent
//   size = [1088, 1920]                   width, height (pixels; integers or integral floats)
//   matrix = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]
//   distortions = [k1, k2, p1, p2]        or [k1, k2, p1, p2, k3] (OpenCV order)
//   rotation = [rx, ry, rz]               cam_from_world, a rotation vector (cv::Rodrigues) or a 3x3 matrix
//   translation = [tx, ty, tz]            cam_from_world translation, in `length_unit`
//   fisheye = false                       optional; true (OpenCV's fisheye model) is not supported
// Cameras keep the order of their tables in the file. Writing gives each camera a table keyed by its name,
// size as integers, five distortion coefficients, rotation as a rotation vector, every double with 17
// significant digits (it reads back to the same double), and a [metadata] table (adjusted = false,
// error = 0.0) as anipose writes.
// A rig written and read back is the same rig to 1e-12 (the rotation goes through a rotation vector).
//
// Pixel centres: all three tools calibrate and project with OpenCV (cv2.calibrateCamera, cv2.projectPoints),
// so the TOML's principal point uses OpenCV's convention, ours: no shift is made.
// World: the TOML does not say which axis is up (Pose2Sim's is Z up, anipose's the board's); the caller
// says it (calib/calibration_up_axis.h) and a Z-up file is converted to and from our Y-up world.
// Units: Pose2Sim and caliscope write metres; anipose writes the unit of its board's square size (often mm).
//
// Errors: a TOML syntax error, a camera table without `matrix` (or another required key), a value of the
// wrong shape or type, a non-finite number, a matrix that is not a pinhole intrinsic matrix, a rotation
// that is not one: mocap::Error naming the file, the line and the key ("cam_01.matrix").
#pragma once

#include <string>

#include "calib/calibration_up_axis.h"
#include "core/camera_rig.h"

namespace mocap {

enum class LengthUnit { kMetre, kMillimetre };

struct TomlCalibrationOptions {
  UpAxis up_axis = UpAxis::kY;                  // The file world's up axis.
  LengthUnit length_unit = LengthUnit::kMetre;  // Unit of `translation` in the file.
};

CameraRig ReadTomlCalibration(const std::string& path, const TomlCalibrationOptions& options = {});
// The same from the file's text; source_name names it in errors.
CameraRig TomlCalibrationFromText(const std::string& text, const std::string& source_name,
                                  const TomlCalibrationOptions& options = {});

// Throws std::invalid_argument when the rig fails its Check() or a camera is named "metadata".
std::string TomlCalibrationText(const CameraRig& rig, const TomlCalibrationOptions& options = {});
void WriteTomlCalibration(const std::string& path, const CameraRig& rig,
                          const TomlCalibrationOptions& options = {});  // Atomic.

}  // namespace mocap
