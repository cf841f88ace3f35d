#include "core/kinematic_model.h"

#include <cmath>
#include <set>

#include "core/error.h"

namespace mocap {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFree:
      return "free";
    case JointType::kBall:
      return "ball";
    case JointType::kHinge:
      return "hinge";
    case JointType::kUniversal:
      return "universal";
    case JointType::kFixed:
      return "fixed";
    case JointType::kCoordinate:
      return "coordinate";
  }
  return "?";
}

std::optional<JointType> JointTypeFromName(const std::string& name) {
  for (JointType t : {JointType::kFree, JointType::kBall, JointType::kHinge, JointType::kUniversal,
                      JointType::kFixed, JointType::kCoordinate}) {
    if (name == JointTypeName(t)) return t;
  }
  return std::nullopt;
}

namespace {

int NumAxes(JointType type) { return type == JointType::kHinge ? 1 : type == JointType::kUniversal ? 2 : 0; }

int NumLimitedAngles(JointType type) { return type == JointType::kBall ? 3 : NumAxes(type); }

void CheckCoordinateJoint(const std::string& model_name, const Joint& j,
                          std::set<std::string>* coordinate_names) {
  const std::string where = "model '" + model_name + "': joint '" + j.name + "'";
  if (j.type != JointType::kCoordinate) {
    MOCAP_CHECK(j.coordinates.empty() && j.transform.empty(),
                where << " of type " << JointTypeName(j.type) << " has coordinates or a spatial transform");
    return;
  }
  MOCAP_CHECK(j.transform.size() == 6, where << " needs 6 transform axes, has " << j.transform.size());
  for (const Coordinate& c : j.coordinates) {
    MOCAP_CHECK(!c.name.empty(), where << " has a coordinate without a name");
    MOCAP_CHECK(coordinate_names->insert(c.name).second,
                where << ": coordinate name '" << c.name << "' used twice");
    MOCAP_CHECK(
        std::isfinite(c.default_value) && std::isfinite(c.range.first) && std::isfinite(c.range.second) &&
            c.range.first <= c.range.second,
        where << ": coordinate '" << c.name << "' needs a finite default and range with lower <= upper");
  }
  for (std::size_t k = 0; k < j.transform.size(); ++k) {
    const TransformAxis& t = j.transform[k];
    MOCAP_CHECK(t.axis.allFinite() && std::abs(t.axis.norm() - 1) < 1e-9,
                where << ": transform axis " << k << " must be a unit vector");
    const int c = t.function.coordinate();
    MOCAP_CHECK(
        t.function.type() == CoordinateFunctionType::kConstant ||
            (c >= 0 && c < static_cast<int>(j.coordinates.size())),
        where << ": transform axis " << k << " uses coordinate " << c << " of " << j.coordinates.size());
  }
  MOCAP_CHECK(j.segment_from_child_frame.translation.allFinite() &&
                  j.segment_from_child_frame.rotation.coeffs().allFinite() &&
                  std::abs(j.segment_from_child_frame.rotation.norm() - 1) < 1e-9,
              where << " needs a finite child frame with a unit rotation");
}

}  // namespace

int ConfigurationSize(const Joint& joint) {
  return joint.type == JointType::kCoordinate ? static_cast<int>(joint.coordinates.size())
                                              : ConfigurationSize(joint.type);
}

int TangentSize(const Joint& joint) {
  return joint.type == JointType::kCoordinate ? static_cast<int>(joint.coordinates.size())
                                              : TangentSize(joint.type);
}

KinematicModel::KinematicModel(std::string name, std::vector<Joint> joints, std::vector<Marker> markers)
    : name_(std::move(name)), joints_(std::move(joints)), markers_(std::move(markers)) {
  MOCAP_CHECK(!joints_.empty(), "model '" << name_ << "': no joints");
  std::set<std::string> names, coordinate_names;
  children_.assign(joints_.size(), {});
  for (int i = 0; i < NumJoints(); ++i) {
    const Joint& j = joints_[i];
    MOCAP_CHECK(!j.name.empty(), "model '" << name_ << "': joint " << i << " has no name");
    MOCAP_CHECK(names.insert(j.name).second,
                "model '" << name_ << "': joint name '" << j.name << "' used twice");
    if (i == 0) {
      MOCAP_CHECK(j.parent == -1, "model '" << name_ << "': joint 0 ('" << j.name << "') must be the root");
    } else {
      MOCAP_CHECK(j.parent >= 0 && j.parent < i,
                  "model '" << name_ << "': joint '" << j.name << "' must have a parent listed before it");
      MOCAP_CHECK(j.type != JointType::kFree,
                  "model '" << name_ << "': only the root may be free ('" << j.name << "')");
      children_[j.parent].push_back(i);
    }
    MOCAP_CHECK(static_cast<int>(j.axes.size()) == NumAxes(j.type),
                "model '" << name_ << "': joint '" << j.name << "' of type " << JointTypeName(j.type)
                          << " needs " << NumAxes(j.type) << " axes, has " << j.axes.size());
    for (const auto& axis : j.axes) {
      MOCAP_CHECK(axis.allFinite() && std::abs(axis.norm() - 1) < 1e-9,
                  "model '" << name_ << "': joint '" << j.name << "' axis must be a unit vector");
    }
    MOCAP_CHECK(j.limits_rad.empty() || static_cast<int>(j.limits_rad.size()) == NumLimitedAngles(j.type),
                "model '" << name_ << "': joint '" << j.name << "' needs " << NumLimitedAngles(j.type)
                          << " limits or none, has " << j.limits_rad.size());
    for (const auto& [lo, hi] : j.limits_rad) {
      MOCAP_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo <= hi,
                  "model '" << name_ << "': joint '" << j.name << "' has an invalid limit");
    }
    MOCAP_CHECK(j.offset_in_parent.allFinite() && j.rest_rotation.coeffs().allFinite() &&
                    std::abs(j.rest_rotation.norm() - 1) < 1e-9 && j.static_rotation.coeffs().allFinite() &&
                    std::abs(j.static_rotation.norm() - 1) < 1e-9,
                "model '" << name_ << "': joint '" << j.name
                          << "' needs a finite offset and unit rest and static rotations");
    if (j.capsule) {
      MOCAP_CHECK(j.capsule->from_in_segment.allFinite() && j.capsule->to_in_segment.allFinite() &&
                      std::isfinite(j.capsule->radius_m) && j.capsule->radius_m >= 0,
                  "model '" << name_ << "': joint '" << j.name << "' has an invalid capsule");
    }
    CheckCoordinateJoint(name_, j, &coordinate_names);
    q_offsets_.push_back(nq_);
    v_offsets_.push_back(nv_);
    nq_ += ConfigurationSize(j);
    nv_ += TangentSize(j);
  }
  std::set<std::string> marker_names;
  for (const Marker& m : markers_) {
    MOCAP_CHECK(!m.name.empty(), "model '" << name_ << "': a marker has no name");
    MOCAP_CHECK(marker_names.insert(m.name).second,
                "model '" << name_ << "': marker '" << m.name << "' used twice");
    MOCAP_CHECK(m.segment >= 0 && m.segment < NumJoints(),
                "model '" << name_ << "': marker '" << m.name << "' is on a segment that does not exist");
    MOCAP_CHECK(m.offset_in_segment.allFinite() && std::isfinite(m.weight) && m.weight >= 0 &&
                    std::isfinite(m.diameter_m) && m.diameter_m >= 0 && m.placement_sd_m.allFinite() &&
                    m.placement_sd_m.minCoeff() >= 0,
                "model '" << name_ << "': marker '" << m.name << "' has invalid numbers");
  }
}

std::optional<int> KinematicModel::JointIndex(const std::string& name) const {
  for (int i = 0; i < NumJoints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<int> KinematicModel::MarkerIndex(const std::string& name) const {
  for (int i = 0; i < NumMarkers(); ++i) {
    if (markers_[i].name == name) return i;
  }
  return std::nullopt;
}

std::vector<std::string> KinematicModel::JointNames() const {
  std::vector<std::string> names;
  for (const Joint& j : joints_) names.push_back(j.name);
  return names;
}

std::vector<std::string> KinematicModel::MarkerNames() const {
  std::vector<std::string> names;
  for (const Marker& m : markers_) names.push_back(m.name);
  return names;
}

KinematicModel KinematicModel::WithMarkers(std::vector<Marker> markers) const {
  KinematicModel model(name_, joints_, std::move(markers));
  model.coordinate_tasks_ = coordinate_tasks_;
  return model;
}

std::optional<KinematicModel::CoordinateRef> KinematicModel::FindCoordinate(const std::string& name) const {
  for (int j = 0; j < NumJoints(); ++j) {
    const std::vector<Coordinate>& coordinates = joints_[j].coordinates;
    for (int i = 0; i < static_cast<int>(coordinates.size()); ++i) {
      if (coordinates[i].name == name) return CoordinateRef{j, i, q_offsets_[j] + i};
    }
  }
  return std::nullopt;
}

std::vector<std::string> KinematicModel::CoordinateNames() const {
  std::vector<std::string> names;
  for (const Joint& j : joints_) {
    for (const Coordinate& c : j.coordinates) names.push_back(c.name);
  }
  return names;
}

KinematicModel KinematicModel::WithCoordinateTasks(std::vector<CoordinateTask> tasks) const {
  for (const CoordinateTask& task : tasks) {
    MOCAP_CHECK(FindCoordinate(task.coordinate).has_value(),
                "model '" << name_ << "': coordinate task names coordinate '" << task.coordinate
                          << "', which the model lacks");
    MOCAP_CHECK(std::isfinite(task.weight) && task.weight >= 0 && std::isfinite(task.value),
                "model '" << name_ << "': coordinate task '" << task.coordinate << "' has invalid numbers");
  }
  KinematicModel model = *this;
  model.coordinate_tasks_ = std::move(tasks);
  return model;
}

}  // namespace mocap
