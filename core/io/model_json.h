// core/io/model_json.h — the mocap-model/1 schema: a kinematic chain and its marker set.
//
// {
//   "format": "mocap-model/1", "name": "fullbody", "units": "m", "up_axis": "y",
//   "joints": [                                parents before children; the first is the root
//     {"name": "pelvis", "parent": null,
//      "type": "free",                         free | ball | hinge | universal | fixed | coordinate
//      "offset_m": [0, 0, 0],                  joint origin in the parent's frame at rest
//      "rest_rotation_wxyz": [1, 0, 0, 0],    optional: parent_from_joint rotation at rest (default identity)
//      "static_rotation_deg": [0, 0, 15],     optional: local rotation in the static posture, rotation vector
//                                             (axis times angle, degrees; default none: the rest pose)
//      "axes": [[1, 0, 0]],                    hinge: one axis, universal: two; in the joint frame
//      "limits_deg": [[-10, 150]],             optional: one [lower, upper] per angle (ball: rotation vector)
//      "capsule": {"from_m": [0, 0, 0], "to_m": [0, -0.4, 0], "radius_m": 0.06}},    optional: body shape
//     ...],
//   "markers": [{"name": "LASI", "segment": "pelvis", "offset_m": [..], "weight": 1, "diameter_m": 0.014,
//                "placement_sd_m": [0.01, 0.01, 0.01]},   optional: Marker::placement_sd_m (default 0: none)
//               ...]
// }
// A coordinate-driven joint (kinematic_model.h) has "type": "coordinate", no "axes" or "limits_deg", and
//      "coordinates": [{"name": "knee_angle_r", "kind": "rotational",     rotational (radians) | translational (m)
//                       "default": 0, "range": [-2.0944, 0.1745],         in the coordinate's unit
//                       "clamped": false, "locked": false}, ...],          optional, default false
//      "transform": [six {"axis": [0, 0, 1], "function": F}: rotation1..3 then translation1..3],
//      "child_frame": {"offset_m": [..], "rotation_wxyz": [..]}           optional: segment_from_child_frame
//   where F is {"type": "constant", "value": v} | {"type": "linear", "coordinate": "knee_angle_r",
//   "slope": 1, "intercept": 0} | {"type": "spline", "coordinate": "knee_angle_r", "end": "simm" | "natural",
//   "x": [..], "y": [..]} (spline x in the coordinate's unit, y in radians or metres as the axis).
// An optional top-level "coordinate_tasks": [{"coordinate": "subtalar_angle_r", "weight": 1000,
// "target": "default_value" | "manual_value" | "from_file", "value": 0}] carries IK coordinate tasks (value
// in the coordinate's unit, used by manual_value). Files without these keys (the first mocap-model/1 files)
// read as before.
//
// "parent" and "segment" name joints. weight (default 1) and diameter_m (default 0.014) are optional. Axes
// need not be unit length (they are normalised); a rest rotation must be unit length within 1e-6.
//
// Errors: mocap::Error naming the file and the JSON path ("model.json:joints[2].parent: parent 'femur' is
// not listed before this joint"). What KinematicModel's constructor rejects (a name used twice, a hinge with
// two axes, a lower limit above the upper) is reported with the file and "joints" or "markers", and names
// the joint or marker.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/kinematic_model.h"

namespace mocap {

KinematicModel ReadModelJson(const std::string& path);
KinematicModel ModelFromJson(const nlohmann::json& json, const std::string& source_name);
nlohmann::json ModelToJson(const KinematicModel& model);
void WriteModelJson(const std::string& path, const KinematicModel& model);  // Atomic.

}  // namespace mocap
