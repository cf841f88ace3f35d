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
  }
  return "?";
}

std::optional<JointType> JointTypeFromName(const std::string& name) {
  for (JointType t :
       {JointType::kFree, JointType::kBall, JointType::kHinge, JointType::kUniversal, JointType::kFixed}) {
    if (name == JointTypeName(t)) return t;
  }
  return std::nullopt;
}

namespace {

int NumAxes(JointType type) { return type == JointType::kHinge ? 1 : type == JointType::kUniversal ? 2 : 0; }

int NumLimitedAngles(JointType type) { return type == JointType::kBall ? 3 : NumAxes(type); }

}  // namespace

KinematicModel::KinematicModel(std::string name, std::vector<Joint> joints, std::vector<Marker> markers)
    : name_(std::move(name)), joints_(std::move(joints)), markers_(std::move(markers)) {
  MOCAP_CHECK(!joints_.empty(), "model '" << name_ << "': no joints");
  std::set<std::string> names;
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
    MOCAP_CHECK(
        j.offset_in_parent.allFinite() && j.rest_rotation.coeffs().allFinite() &&
            std::abs(j.rest_rotation.norm() - 1) < 1e-9,
        "model '" << name_ << "': joint '" << j.name << "' needs a finite offset and unit rest rotation");
    if (j.capsule) {
      MOCAP_CHECK(j.capsule->from_in_segment.allFinite() && j.capsule->to_in_segment.allFinite() &&
                      std::isfinite(j.capsule->radius_m) && j.capsule->radius_m >= 0,
                  "model '" << name_ << "': joint '" << j.name << "' has an invalid capsule");
    }
    q_offsets_.push_back(nq_);
    v_offsets_.push_back(nv_);
    nq_ += ConfigurationSize(j.type);
    nv_ += TangentSize(j.type);
  }
  std::set<std::string> marker_names;
  for (const Marker& m : markers_) {
    MOCAP_CHECK(!m.name.empty(), "model '" << name_ << "': a marker has no name");
    MOCAP_CHECK(marker_names.insert(m.name).second,
                "model '" << name_ << "': marker '" << m.name << "' used twice");
    MOCAP_CHECK(m.segment >= 0 && m.segment < NumJoints(),
                "model '" << name_ << "': marker '" << m.name << "' is on a segment that does not exist");
    MOCAP_CHECK(m.offset_in_segment.allFinite() && std::isfinite(m.weight) && m.weight >= 0 &&
                    std::isfinite(m.diameter_m) && m.diameter_m >= 0,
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
  return KinematicModel(name_, joints_, std::move(markers));
}

}  // namespace mocap
