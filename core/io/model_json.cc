#include "core/io/model_json.h"

#include <cmath>
#include <map>

#include "core/error.h"
#include "core/io/json_util.h"
#include "core/rotation_vector.h"
#include "core/units.h"

namespace mocap {

namespace {

CoordinateFunction FunctionFromJson(const JsonCursor& f, const std::vector<Coordinate>& coordinates) {
  const std::string type = f["type"].String();
  if (type == "constant") return CoordinateFunction::Constant(f["value"].Double());
  if (type != "linear" && type != "spline") f["type"].Fail("expected constant, linear or spline");
  const std::string name = f["coordinate"].String();
  int coordinate = -1;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    if (coordinates[i].name == name) coordinate = static_cast<int>(i);
  }
  if (coordinate < 0) f["coordinate"].Fail("'" + name + "' is not a coordinate of this joint");
  if (type == "linear")
    return CoordinateFunction::Linear(coordinate, f["slope"].Double(), f["intercept"].Double());
  const std::string end = f.StringOr("end", "simm");
  if (end != "simm" && end != "natural") f["end"].Fail("expected simm or natural");
  const Eigen::VectorXd x = f["x"].Vector(), y = f["y"].Vector();
  try {
    return CoordinateFunction::Spline(
        coordinate, std::vector<double>(x.begin(), x.end()), std::vector<double>(y.begin(), y.end()),
        end == "simm" ? SplineEndCondition::kSimm : SplineEndCondition::kNatural);
  } catch (const std::invalid_argument& e) {
    f.Fail(e.what());
  }
}

void ReadCoordinateJoint(const JsonCursor& j, Joint* joint) {
  const JsonCursor cs = j["coordinates"];
  for (std::size_t i = 0; i < cs.Size(); ++i) {
    const JsonCursor c = cs[i];
    Coordinate coordinate;
    coordinate.name = c["name"].String();
    const std::string kind = c["kind"].String();
    if (kind != "rotational" && kind != "translational")
      c["kind"].Fail("expected rotational or translational");
    coordinate.kind = kind == "rotational" ? CoordinateKind::kRotational : CoordinateKind::kTranslational;
    coordinate.default_value = c.DoubleOr("default", 0);
    const Eigen::VectorXd range = c["range"].Vector(2);
    coordinate.range = {range[0], range[1]};
    coordinate.clamped = c.Has("clamped") && c["clamped"].Bool();
    coordinate.locked = c.Has("locked") && c["locked"].Bool();
    joint->coordinates.push_back(coordinate);
  }
  const JsonCursor ts = j["transform"];
  if (ts.Size() != 6) ts.Fail("expected 6 transform axes (3 rotations, then 3 translations)");
  for (std::size_t k = 0; k < 6; ++k) {
    const Eigen::Vector3d axis = ts[k]["axis"].Vector3();
    if (!(axis.norm() > 1e-9)) ts[k]["axis"].Fail("axis must not be zero");
    // A unit axis is kept as written, so that writing and reading again gives the same file.
    joint->transform.push_back({std::abs(axis.norm() - 1) < 1e-12 ? axis : axis.normalized(),
                                FunctionFromJson(ts[k]["function"], joint->coordinates)});
  }
  if (j.Has("child_frame")) {
    const JsonCursor c = j["child_frame"];
    joint->segment_from_child_frame.translation = c["offset_m"].Vector3();
    const Eigen::Vector4d q = c["rotation_wxyz"].Vector(4);
    if (std::abs(q.norm() - 1) > 1e-6) c["rotation_wxyz"].Fail("expected a unit quaternion");
    joint->segment_from_child_frame.rotation = FromWxyz(std::abs(q.norm() - 1) < 1e-12 ? q : q.normalized());
  }
}

nlohmann::json FunctionToJson(const CoordinateFunction& f, const Joint& joint) {
  nlohmann::json j = {{"type", CoordinateFunctionTypeName(f.type())}};
  switch (f.type()) {
    case CoordinateFunctionType::kConstant:
      j["value"] = f.value();
      break;
    case CoordinateFunctionType::kLinear:
      j["coordinate"] = joint.coordinates[f.coordinate()].name;
      j["slope"] = f.slope();
      j["intercept"] = f.intercept();
      break;
    case CoordinateFunctionType::kSpline:
      j["coordinate"] = joint.coordinates[f.coordinate()].name;
      j["end"] = SplineEndConditionName(f.end_condition());
      j["x"] = f.x();
      j["y"] = f.y();
      break;
  }
  return j;
}

void WriteCoordinateJoint(const Joint& joint, nlohmann::json* j) {
  nlohmann::json coordinates = nlohmann::json::array();
  for (const Coordinate& c : joint.coordinates) {
    coordinates.push_back({{"name", c.name},
                           {"kind", c.kind == CoordinateKind::kRotational ? "rotational" : "translational"},
                           {"default", c.default_value},
                           {"range", {c.range.first, c.range.second}},
                           {"clamped", c.clamped},
                           {"locked", c.locked}});
  }
  (*j)["coordinates"] = coordinates;
  nlohmann::json transform = nlohmann::json::array();
  for (const TransformAxis& t : joint.transform) {
    transform.push_back({{"axis", ToJson(t.axis)}, {"function", FunctionToJson(t.function, joint)}});
  }
  (*j)["transform"] = transform;
  const Rigid3d& c = joint.segment_from_child_frame;
  if (!c.rotation.isApprox(Eigen::Quaterniond::Identity(), 0) || !c.translation.isZero(0)) {
    const Eigen::Vector4d q = ToWxyz(c.rotation);
    (*j)["child_frame"] = {{"offset_m", ToJson(c.translation)}, {"rotation_wxyz", {q[0], q[1], q[2], q[3]}}};
  }
}

const char* TargetName(CoordinateTask::Target target) {
  switch (target) {
    case CoordinateTask::Target::kDefaultValue:
      return "default_value";
    case CoordinateTask::Target::kManualValue:
      return "manual_value";
    case CoordinateTask::Target::kFromFile:
      break;
  }
  return "from_file";
}

}  // namespace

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
    // Here, not only in the constructor: a later joint naming the lost one as its parent would fail first,
    // with a message that hides the duplicate.
    if (index.count(joint.name)) j["name"].Fail("joint name '" + joint.name + "' used twice");
    if (!j["parent"].value().is_null()) {
      const std::string parent = j["parent"].String();
      const auto it = index.find(parent);
      if (it == index.end()) j["parent"].Fail("parent '" + parent + "' is not listed before this joint");
      joint.parent = it->second;
    }
    const auto type = JointTypeFromName(j["type"].String());
    if (!type) j["type"].Fail("expected free, ball, hinge, universal, fixed or coordinate");
    joint.type = *type;
    joint.offset_in_parent = j["offset_m"].Vector3();
    if (j.Has("rest_rotation_wxyz")) {
      // Files carry a few digits: accept a quaternion within 1e-6 of unit length and normalise it.
      const Eigen::Vector4d q = j["rest_rotation_wxyz"].Vector(4);
      if (std::abs(q.norm() - 1) > 1e-6) j["rest_rotation_wxyz"].Fail("expected a unit quaternion");
      joint.rest_rotation = FromWxyz(q.normalized());
    }
    if (j.Has("static_rotation_deg"))
      joint.static_rotation =
          QuaternionFromRotationVector<double>(j["static_rotation_deg"].Vector3() * kRadPerDeg);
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
    if (joint.type == JointType::kCoordinate) ReadCoordinateJoint(j, &joint);
    if (j.Has("capsule")) {
      const JsonCursor c = j["capsule"];
      joint.capsule = Capsule{c["from_m"].Vector3(), c["to_m"].Vector3(), c["radius_m"].Double()};
    }
    index.emplace(joint.name, static_cast<int>(joints.size()));
    joints.push_back(joint);
  }
  KinematicModel model = WithInputContext(
      source_name, "joints", [&] { return KinematicModel(root.StringOr("name", ""), std::move(joints)); });
  if (root.Has("coordinate_tasks")) {
    std::vector<CoordinateTask> tasks;
    const JsonCursor ts = root["coordinate_tasks"];
    for (std::size_t i = 0; i < ts.Size(); ++i) {
      CoordinateTask task;
      task.coordinate = ts[i]["coordinate"].String();
      task.weight = ts[i].DoubleOr("weight", 1);
      const std::string target = ts[i].StringOr("target", "default_value");
      bool known = false;
      for (auto t : {CoordinateTask::Target::kDefaultValue, CoordinateTask::Target::kManualValue,
                     CoordinateTask::Target::kFromFile}) {
        if (target == TargetName(t)) task.target = t, known = true;
      }
      if (!known) ts[i]["target"].Fail("expected default_value, manual_value or from_file");
      task.value = ts[i].DoubleOr("value", 0);
      tasks.push_back(task);
    }
    model =
        WithInputContext(source_name, "coordinate_tasks", [&] { return model.WithCoordinateTasks(tasks); });
  }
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
    if (m.Has("placement_sd_m")) marker.placement_sd_m = m["placement_sd_m"].Vector3();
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
    if (!joint.static_rotation.isApprox(Eigen::Quaterniond::Identity(), 0))
      j["static_rotation_deg"] =
          ToJson(Eigen::Vector3d(RotationVectorFromQuaternion(joint.static_rotation) / kRadPerDeg));
    if (!joint.axes.empty()) {
      j["axes"] = nlohmann::json::array();
      for (const auto& axis : joint.axes) j["axes"].push_back(ToJson(axis));
    }
    if (!joint.limits_rad.empty()) {
      j["limits_deg"] = nlohmann::json::array();
      for (const auto& [lo, hi] : joint.limits_rad) j["limits_deg"].push_back({RadToDeg(lo), RadToDeg(hi)});
    }
    if (joint.type == JointType::kCoordinate) WriteCoordinateJoint(joint, &j);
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
    if (!m.placement_sd_m.isZero()) markers.back()["placement_sd_m"] = ToJson(m.placement_sd_m);
  }
  nlohmann::json out = {{"format", "mocap-model/1"}, {"name", model.Name()}, {"units", "m"}, {"up_axis", "y"},
                        {"joints", joints},          {"markers", markers}};
  if (!model.coordinate_tasks().empty()) {
    nlohmann::json tasks = nlohmann::json::array();
    for (const CoordinateTask& t : model.coordinate_tasks()) {
      tasks.push_back({{"coordinate", t.coordinate},
                       {"weight", t.weight},
                       {"target", TargetName(t.target)},
                       {"value", t.value}});
    }
    out["coordinate_tasks"] = tasks;
  }
  return out;
}

void WriteModelJson(const std::string& path, const KinematicModel& model) {
  WriteJsonFile(path, ModelToJson(model));
}

}  // namespace mocap
