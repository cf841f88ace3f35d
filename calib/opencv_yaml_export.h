// calib/opencv_yaml_export.h — writes a rig as OpenCV YAML (cv::FileStorage), for programs that read
// calibrations with cv::FileStorage (OpenCV's calibration samples use the same key names per camera).
//
// Layout:
//   %YAML:1.0
//   format: "mocap-rig/1"
//   units: "m"                 translation unit
//   up_axis: "y"               or "z" when written with up_axis = kZ (calib/calibration_up_axis.h)
//   pixel_centres: "integers"  OpenCV's convention and ours: the top-left pixel's centre is (0, 0)
//   cameras:                   a sequence, in the rig's order, of maps:
//     name, image_width, image_height (pixels),
//     camera_matrix (3x3 !!opencv-matrix, pixels), distortion_coefficients (1x5: k1, k2, p1, p2, k3),
//     rotation_matrix (3x3, cam_from_world R), rotation_vector (3x1, cv::Rodrigues of R),
//     translation (3x1, cam_from_world t, metres).
// cv::FileStorage writes doubles with 17 significant digits (%.16e): they read back to the same double.
#pragma once

#include <string>

#include "calib/calibration_up_axis.h"
#include "core/camera_rig.h"

namespace mocap {

struct OpenCvYamlExportOptions {
  UpAxis up_axis = UpAxis::kY;  // The written world's up axis; kZ converts from our Y up.
};

// Throws std::invalid_argument when the rig fails its Check().
std::string OpenCvYamlText(const CameraRig& rig, const OpenCvYamlExportOptions& options = {});
void WriteOpenCvYaml(const std::string& path, const CameraRig& rig,
                     const OpenCvYamlExportOptions& options = {});  // Atomic.

}  // namespace mocap
