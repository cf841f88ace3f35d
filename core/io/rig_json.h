// core/io/rig_json.h — the rig.json contract (guide, section 4):
// {"format": "mocap-rig/1", "units": "m", "up_axis": "y", "cameras": [{"name", "image_size_px": [w, h],
//  "model": "opencv", "fx_px", "fy_px", "cx_px", "cy_px", "distortion": {"k1", "k2", "p1", "p2", "k3"},
//  "cam_from_world": {"R": 3x3 rows, "t_m": [tx, ty, tz]}}]}.
// "model" names the camera model (core/camera.h); a camera without it is "opencv", a name no model has is an
// error naming its JSON path. Distortion coefficients left out are 0.
// R must be a rotation (orthonormal, det +1, to 1e-6); it is re-orthonormalised on reading.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/camera_rig.h"

namespace mocap {

CameraRig ReadRigJson(const std::string& path);
CameraRig RigFromJson(const nlohmann::json& json, const std::string& source_name);
nlohmann::json RigToJson(const CameraRig& rig);
void WriteRigJson(const std::string& path, const CameraRig& rig);  // Atomic.

}  // namespace mocap
