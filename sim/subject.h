// sim/subject.h — synthetic subjects: a template model (data/models/fullbody.json by default) varied by
// height and per-segment length scaling, marker placement offsets and an optional soft-tissue artefact.
//
// Scaling. Segment j's factor s_j = height_scale * u_j, u_j uniform in [1 - v, 1 + v] (v =
// segment_length_variation). Left and right segments of a pair (names "l_x"/"r_x", "left_x"/"right_x",
// "Left"/"Right" prefixes) share one draw, so the subject stays symmetric. s_j multiplies everything that
// lives in segment j's frame: the offsets of j's child joints, j's capsule end points, and the offsets of j's
// markers. Capsule radii scale with height_scale only.
//
// Marker offsets. Each marker is then moved by a random vector: direction uniform on the sphere, length
// uniform in [0, marker_offset_variation_m]. A marker that ends up inside its own segment's capsule is pushed
// radially out so that its centre lies one marker radius (plus 1 mm) outside the capsule surface: markers sit
// on the skin.
//
// Soft tissue. With soft_tissue_amplitude_m > 0 every marker moves smoothly relative to its segment, in the
// segment frame:
//   offset_i(t) = A * (sin(2 pi f_i t + phi_ix), sin(2 pi f_i t + phi_iy), sin(2 pi f_i t + phi_iz)),
// f_i = soft_tissue_frequency_hz * uniform[0.8, 1.2], phases uniform in [0, 2 pi). The model keeps the mean
// (artefact-free) offsets; SkinMarkerPositions adds the artefact.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/rigid3.h"

namespace mocap::sim {

struct SubjectOptions {
  double height_scale = 1.0;              // Uniform scale of every length of the template (> 0).
  double segment_length_variation = 0;    // v in [0, 0.5): per-segment factor uniform in [1 - v, 1 + v].
  double marker_offset_variation_m = 0;   // Largest marker displacement, metres (>= 0).
  double soft_tissue_amplitude_m = 0;     // Per-axis amplitude of the soft-tissue artefact, metres (>= 0).
  double soft_tissue_frequency_hz = 1.5;  // Mean frequency of the artefact (> 0).
  void Check() const;                     // Throws std::invalid_argument naming the bad field.
};

struct Subject {
  KinematicModel model;               // The true subject (segment lengths, mean marker offsets).
  std::vector<double> segment_scale;  // s_j per joint.
  double soft_tissue_amplitude_m = 0;
  std::vector<double> soft_tissue_frequency_hz;        // Per marker.
  std::vector<Eigen::Vector3d> soft_tissue_phase_rad;  // Per marker.

  bool HasSoftTissue() const { return soft_tissue_amplitude_m > 0; }
  // The artefact of marker i at time t, in its segment's frame (zero without soft tissue).
  Eigen::Vector3d SoftTissueOffset(int marker, double time_s) const;
  // World positions of the markers on the skin: FK marker positions plus the artefact rotated into the world.
  std::vector<Eigen::Vector3d> SkinMarkerPositions(const std::vector<Rigid3d>& world_from_segment,
                                                   double time_s) const;
};

// A subject from a template. Deterministic in `seed` (see sim/random.h: the stream "subject" of that seed).
Subject MakeSubject(const KinematicModel& template_model, const SubjectOptions& options, std::uint64_t seed);

// Index of the mirror segment of joint j (l_/r_ pairs as above), or j itself when it has none.
int MirrorJoint(const KinematicModel& model, int joint);

}  // namespace mocap::sim
