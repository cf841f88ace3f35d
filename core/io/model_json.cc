#include "core/io/model_json.h"

#include <cmath>
#include <map>

#include "core/error.h"
#include "core/io/json_util.h"
#include "core/units.h"

namespace mocap {

// Reads what the file says and resolves names to indices; KinematicModel's constructor validates the rest
// (unique names, a single root listed first, axes and limits sized for each type, non-negative sizes), and
// its message, naming the joint or marker, is wrapped once with the file and "joints" or "markers".
KinematicModel ModelFromJson(const nlohmann::json& json, const std::string& source_name) {
  const JsonCursor root(json, source_name);
  if (root["format"].String() != "mocap-model/1") root["format"].Fail("expected \"mocap-model/1\"");
  if (root.StringOr("units", "m") != "m") root["units"].Fail("expected \"m\"");
  if (root.StringOr("up_axis", "y") != "y") root["up_axis"].Fail("expected \"y\"");
  std::vector<Joint> joints;
  std::map<std::string, int> index;
  const JsonCursor js = root["joints"];
  for (std::size_t i = 0; i < js.Size(); ++i) {
    const JsonCursor j = js[i];
    Joint joint;
    joint.name = j["name"].String();
    if (!j["parent"].value().is_null()) {
      const std::string parent = j["parent"].String();
      const auto it = index.find(parent);
      if (it == index.end()) j["parent"].Fail("parent '" + parent + "' is not listed before this joint");
      joint.parent = it->second;
    }
    const auto type = JointTypeFromName(j["type"].String());
    if (!type) j["type"].Fail("expected free, ball, hinge, universal or fixed");
    joint.type = *type;
    joint.offset_in_parent = j["offset_m"].Vector3();
    if (j.Has("rest_rotation_wxyz")) {
      // Files carry a few digits: accept a quaternion within 1e-6 of unit length and normalise it.
      const Eigen::Vector4d q = j["rest_rotation_wxyz"].Vector(4);
      if (std::abs(q.norm() - 1) > 1e-6) j["rest_rotation_wxyz"].Fail("expected a unit quaternion");
      joint.rest_rotation = FromWxyz(q.normalized());
    }
    const bool needs_axes = joint.type == JointType::kHinge || joint.type == JointType::kUniversal;
    if (needs_axes || j.Has("axes")) {
      const JsonCursor axes = j["axes"];
      for (std::size_t a = 0; a < axes.Size(); ++a) {
        // Axes need not be unit length in the file; a zero axis has no direction to normalise to.
        const Eigen::Vector3d axis = axes[a].Vector3();
        if (!(axis.norm() > 1e-9)) axes[a].Fail("axis must not be zero");
        joint.axes.push_back(axis.normalized());
      }
    }
    if (j.Has("limits_deg")) {
      const JsonCursor limits = j["limits_deg"];
      for (std::size_t a = 0; a < limits.Size(); ++a) {
        const Eigen::VectorXd l = limits[a].Vector(2);
        joint.limits_rad.emplace_back(DegToRad(l[0]), DegToRad(l[1]));
      }
    }
    if (j.Has("capsule")) {
      const JsonCursor c = j["capsule"];
      joint.capsule = Capsule{c["from_m"].Vector3(), c["to_m"].Vector3(), c["radius_m"].Double()};
    }
    index.emplace(joint.name,
                  static_cast<int>(joints.size()));  // A name used twice: the constructor says so.
    joints.push_back(joint);
  }
  KinematicModel model = WithInputContext(
      source_name, "joints", [&] { return KinematicModel(root.StringOr("name", ""), std::move(joints)); });
  if (!root.Has("markers")) return model;
  std::vector<Marker> markers;
  const JsonCursor ms = root["markers"];
  for (std::size_t i = 0; i < ms.Size(); ++i) {
    const JsonCursor m = ms[i];
    Marker marker;
    marker.name = m["name"].String();
    const std::string segment = m["segment"].String();
    const auto it = index.find(segment);
    if (it == index.end()) m["segment"].Fail("unknown segment '" + segment + "'");
    marker.segment = it->second;
    marker.offset_in_segment = m["offset_m"].Vector3();
    marker.weight = m.DoubleOr("weight", 1.0);
    marker.diameter_m = m.DoubleOr("diameter_m", 0.014);
    markers.push_back(marker);
  }
  return WithInputContext(source_name, "markers", [&] { return model.WithMarkers(std::move(markers)); });
}

KinematicModel ReadModelJson(const std::string& path) { return ModelFromJson(ReadJsonFile(path), path); }

nlohmann::json ModelToJson(const KinematicModel& model) {
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& joint : model.joints()) {
    nlohmann::json j = {
        {"name", joint.name},
        {"parent", joint.parent < 0 ? nlohmann::json() : nlohmann::json(model.joint(joint.parent).name)},
        {"type", JointTypeName(joint.type)},
        {"offset_m", ToJson(joint.offset_in_parent)}};
    if (!joint.rest_rotation.isApprox(Eigen::Quaterniond::Identity(), 0)) {
      const Eigen::Vector4d q = ToWxyz(joint.rest_rotation);
      j["rest_rotation_wxyz"] = {q[0], q[1], q[2], q[3]};
    }
    if (!joint.axes.empty()) {
      j["axes"] = nlohmann::json::array();
      for (const auto& axis : joint.axes) j["axes"].push_back(ToJson(axis));
    }
    if (!joint.limits_rad.empty()) {
      j["limits_deg"] = nlohmann::json::array();
      for (const auto& [lo, hi] : joint.limits_rad) j["limits_deg"].push_back({RadToDeg(lo), RadToDeg(hi)});
    }
    if (joint.capsule) {
      j["capsule"] = {{"from_m", ToJson(joint.capsule->from_in_segment)},
                      {"to_m", ToJson(joint.capsule->to_in_segment)},
                      {"radius_m", joint.capsule->radius_m}};
    }
    joints.push_back(j);
  }
  nlohmann::json markers = nlohmann::json::array();
  for (const Marker& m : model.markers()) {
    markers.push_back({{"name", m.name},
                       {"segment", model.joint(m.segment).name},
                       {"offset_m", ToJson(m.offset_in_segment)},
                       {"weight", m.weight},
                       {"diameter_m", m.diameter_m}});
  }
  return {{"format", "mocap-model/1"}, {"name", model.Name()}, {"units", "m"}, {"up_axis", "y"},
          {"joints", joints},          {"markers", markers}};
}

void WriteModelJson(const std::string& path, const KinematicModel& model) {
  WriteJsonFile(path, ModelToJson(model));
}

}  // namespace mocap
