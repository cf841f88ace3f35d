#include "sim/subject.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/error.h"
#include "core/forward_kinematics.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {

// The name of the other side ("l_hip" <-> "r_hip", "LeftArm" <-> "RightArm"), or nullopt.
std::optional<std::string> MirrorName(const std::string& name) {
  const std::pair<const char*, const char*> prefixes[] = {{"l_", "r_"},        {"r_", "l_"},
                                                          {"left_", "right_"}, {"right_", "left_"},
                                                          {"Left", "Right"},   {"Right", "Left"}};
  for (const auto& [from, to] : prefixes) {
    const std::string f(from);
    if (name.size() > f.size() && name.compare(0, f.size(), f) == 0)
      return std::string(to) + name.substr(f.size());
  }
  return std::nullopt;
}

// Closest point to p on the segment [a, b].
Eigen::Vector3d ClosestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

void SubjectOptions::Check() const {
  MOCAP_CHECK(std::isfinite(height_scale) && height_scale > 0,
              "height_scale must be positive, got " << height_scale);
  MOCAP_CHECK(segment_length_variation >= 0 && segment_length_variation < 0.5,
              "segment_length_variation must be in [0, 0.5), got " << segment_length_variation);
  MOCAP_CHECK(marker_offset_variation_m >= 0 && marker_offset_variation_m < 0.2,
              "marker_offset_variation_m must be in [0, 0.2), got " << marker_offset_variation_m);
  MOCAP_CHECK(soft_tissue_amplitude_m >= 0 && soft_tissue_amplitude_m < 0.05,
              "soft_tissue_amplitude_m must be in [0, 0.05), got " << soft_tissue_amplitude_m);
  MOCAP_CHECK(soft_tissue_frequency_hz > 0, "soft_tissue_frequency_hz must be positive");
}

int MirrorJoint(const KinematicModel& model, int joint) {
  const auto other = MirrorName(model.joint(joint).name);
  if (!other) return joint;
  return model.JointIndex(*other).value_or(joint);
}

Eigen::Vector3d Subject::SoftTissueOffset(int marker, double time_s) const {
  if (!HasSoftTissue()) return Eigen::Vector3d::Zero();
  const double w = 2 * std::numbers::pi * soft_tissue_frequency_hz[marker] * time_s;
  const Eigen::Vector3d& phi = soft_tissue_phase_rad[marker];
  return soft_tissue_amplitude_m *
         Eigen::Vector3d(std::sin(w + phi.x()), std::sin(w + phi.y()), std::sin(w + phi.z()));
}

std::vector<Eigen::Vector3d> Subject::SkinMarkerPositions(const std::vector<Rigid3d>& world_from_segment,
                                                          double time_s) const {
  std::vector<Eigen::Vector3d> positions = MarkerPositionsInWorld(model, world_from_segment);
  if (HasSoftTissue()) {
    for (int i = 0; i < model.NumMarkers(); ++i) {
      positions[i] += world_from_segment[model.marker(i).segment].rotation * SoftTissueOffset(i, time_s);
    }
  }
  return positions;
}

Subject MakeSubject(const KinematicModel& template_model, const SubjectOptions& options, std::uint64_t seed) {
  options.Check();
  std::mt19937_64 rng = StreamRng(seed, "subject");
  const int n = template_model.NumJoints();
  Subject subject;
  subject.segment_scale.assign(n, 0.0);
  // Draw in joint order; a right segment whose left partner was drawn takes the same factor.
  for (int j = 0; j < n; ++j) {
    const int mirror = MirrorJoint(template_model, j);
    const double u = Uniform(rng, 1 - options.segment_length_variation, 1 + options.segment_length_variation);
    subject.segment_scale[j] = (mirror < j)
                                   ? subject.segment_scale[mirror]
                                   : options.height_scale * (options.segment_length_variation > 0 ? u : 1.0);
  }
  std::vector<Joint> joints = template_model.joints();
  for (int j = 0; j < n; ++j) {
    Joint& joint = joints[j];
    if (joint.parent >= 0) joint.offset_in_parent *= subject.segment_scale[joint.parent];
    if (joint.capsule) {
      joint.capsule->from_in_segment *= subject.segment_scale[j];
      joint.capsule->to_in_segment *= subject.segment_scale[j];
      joint.capsule->radius_m *= options.height_scale;
    }
  }
  std::vector<Marker> markers = template_model.markers();
  for (Marker& m : markers) {
    m.offset_in_segment *= subject.segment_scale[m.segment];
    if (options.marker_offset_variation_m > 0) {
      Eigen::Vector3d direction;
      do {
        direction = {Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)};
      } while (direction.squaredNorm() > 1 || direction.squaredNorm() < 1e-6);
      m.offset_in_segment += direction.normalized() * Uniform(rng, 0, options.marker_offset_variation_m);
    }
    if (const auto& capsule = joints[m.segment].capsule) {
      const Eigen::Vector3d axis_point =
          ClosestOnSegment(capsule->from_in_segment, capsule->to_in_segment, m.offset_in_segment);
      const Eigen::Vector3d out = m.offset_in_segment - axis_point;
      const double min_distance = capsule->radius_m + 0.5 * m.diameter_m + 0.001;
      if (out.norm() < min_distance) {
        const Eigen::Vector3d direction = out.norm() > 1e-9 ? out.normalized() : Eigen::Vector3d::UnitZ();
        m.offset_in_segment = axis_point + direction * min_distance;
      }
    }
  }
  subject.model = KinematicModel(template_model.Name(), std::move(joints), std::move(markers));
  subject.soft_tissue_amplitude_m = options.soft_tissue_amplitude_m;
  for (int i = 0; i < subject.model.NumMarkers(); ++i) {
    subject.soft_tissue_frequency_hz.push_back(options.soft_tissue_frequency_hz * Uniform(rng, 0.8, 1.2));
    subject.soft_tissue_phase_rad.emplace_back(Uniform(rng, 0, 2 * std::numbers::pi),
                                               Uniform(rng, 0, 2 * std::numbers::pi),
                                               Uniform(rng, 0, 2 * std::numbers::pi));
  }
  return subject;
}

}  // namespace mocap::sim
