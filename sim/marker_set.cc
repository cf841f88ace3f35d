#include "sim/marker_set.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/io/json_util.h"
#include "core/io/model_json.h"

namespace mocap::sim {

namespace {

using nlohmann::json;

// Capsules along the bones, for skeletons (files) without body shape: from each joint to its child (the
// longest child offset), radius 12% of the length within [0.02, 0.07] m.
std::vector<Joint> WithBoneCapsules(const KinematicModel& model) {
  std::vector<Joint> joints = model.joints();
  for (int j = 0; j < model.NumJoints(); ++j) {
    Eigen::Vector3d longest = Eigen::Vector3d::Zero();
    for (int c : model.Children(j)) {
      if (model.joint(c).offset_in_parent.norm() > longest.norm()) longest = model.joint(c).offset_in_parent;
    }
    if (longest.norm() > 0.03)
      joints[j].capsule = Capsule{{0, 0, 0}, longest, std::clamp(0.12 * longest.norm(), 0.02, 0.07)};
  }
  return joints;
}

}  // namespace

KinematicModel ApplyMarkerSet(const KinematicModel& skeleton, const std::string& markerset_path) {
  const json set = ReadJsonFile(markerset_path);
  const JsonCursor root(set, markerset_path);
  if (root["format"].String() != "mocap-markerset/1") root["format"].Fail("expected \"mocap-markerset/1\"");
  std::vector<Joint> joints = skeleton.joints();
  bool any_capsule = false;
  if (root.Has("capsules")) {
    const JsonCursor caps = root["capsules"];
    for (std::size_t i = 0; i < caps.Size(); ++i) {
      const std::string segment = caps[i]["segment"].String();
      const auto j = skeleton.JointIndex(segment);
      if (!j)
        caps[i]["segment"].Fail("unknown segment '" + segment +
                                "' (not a joint of the motion file's skeleton)");
      joints[*j].capsule =
          Capsule{caps[i]["from_m"].Vector3(), caps[i]["to_m"].Vector3(), caps[i]["radius_m"].Double()};
      any_capsule = true;
    }
  }
  KinematicModel with_capsules(skeleton.Name(), any_capsule ? joints : WithBoneCapsules(skeleton));
  json model_json = ModelToJson(with_capsules);
  model_json["markers"] = root["markers"].value();
  // The model reader checks each marker (segment exists, numbers finite) and names the entry.
  return ModelFromJson(model_json, markerset_path);
}

}  // namespace mocap::sim
