// similarity/motion_template_file.h — a motion template as JSON (`mocap templates learn` writes
// T/template.json, `mocap templates search` reads it):
//   {"format": "mocap-template/1", "name": "...", "frame_rate_hz": 30, "examples": ["..."],
//    "features": ["rhand_moving_forward", ...],            the 39 feature names in table order
//    "values": [[...39 numbers...], ...],                  one row per template frame, in [0, 1]
//    "spread": [[...]], "weights": [[...]]}                 same shape; weights 0 or 1
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "similarity/motion_template.h"

namespace mocap {

struct NamedMotionTemplate {
  std::string name;                   // The class, by default the output folder's name.
  std::vector<std::string> examples;  // The files it was learned from.
  MotionTemplate motion_template;
};

nlohmann::json MotionTemplateToJson(const NamedMotionTemplate& t);
// Throws mocap::Error naming `source` and the JSON path: another format, feature names that are not the
// table's, rows of another length, values outside [0, 1], weights other than 0 and 1.
NamedMotionTemplate MotionTemplateFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace mocap
