// ik/subject_calibration.h — a subject's model from a template and a static trial (and optionally a
// range-of-motion take): segment scale factors, joint offsets and marker offsets, as OpenSim's Scale tool and
// Vicon's subject calibration estimate them, solved jointly with the poses of sampled frames (Ceres).
//
// The template's segment offsets and marker offsets become, per segment j (the joint's frame) and marker i:
//   offset_in_parent_j = s_parent(j) * template_offset_j + d_j      (d_j: the joint centre moved, metres)
//   offset_in_segment_i = s_segment(i) * template_offset_i + e_i    (e_i: the marker moved on its segment)
// with s_j the segment's scale (sim/subject.h's meaning: it scales what lives in segment j's frame). Unknowns:
// every s_j, d_j, e_i and the pose of each sampled frame; cost, in metres:
//   sum over sampled frames f and markers i seen in f of  w_i rho(|x_i(q_f) - target_fi|^2)   (Cauchy)
//   + sum_j (sigma / scale_prior_sd)^2 (s_j / s0 - 1)^2                 scales about the global scale s0
//   + sum_j |d_j|^2 sigma^2 / joint_offset_prior_sd_m^2                 joint centres where the template puts them
//   + sum_i |e_i|^2 sigma^2 / marker_offset_prior_sd_m^2                markers near the template's places
//   + sum over static frames, non-root joints j, tangent entries k of ((q_fj ⊖ static_j)_k sigma / sd_jk)^2
// The last term is the static trial's posture: a subject standing as the marker set's protocol asks
// (Joint::static_rotation, core/kinematic_model.h; the rest pose when the model names none), as OpenSim's
// scale setup states the static pose's coordinates. Without it a static trial cannot tell two joints in series apart
// (neck and head, clavicle and shoulder) nor a segment's orientation from its markers' places. sd_jk is
// static_pose_prior_fraction of half the joint's range on that axis (its limits), so that a posture away
// from the protocol's (arms more abducted) goes to the joint that moves most (the shoulder, not the clavicle);
// static_pose_prior_sd_rad for a joint without limits.
// sigma = marker_noise_m: the priors weigh against a marker's measurement in its own units, so that the data
// move a parameter as far as they can tell it. A static trial alone cannot tell a joint centre from the
// markers around it (the segment never turns about it): d stays near zero and the scales carry the lengths.
// A range-of-motion take turns every segment about its joint, which fixes the joint centres (functional
// joint centres) and the marker offsets.
//
// Held scales (options.segment_scale, from OpenSim's Scale setup, ik/measured_scaling.h): every s_j is
// fixed at its value, without the scale prior, as OpenSim's marker placer works on the scaled model.
//
// Start: s0 = the static markers' vertical extent over the template's at rest; the poses of the sampled frames
// by inverse kinematics (ik/inverse_kinematics.h) of each whole take, warm-started frame to frame, with the
// s0-scaled template, or, with a range of motion, with the subject the static trial alone gives (whose
// parameters also start the joint solve).
//
// Any joint kind of core/kinematic_model.h: coordinate joints (OpenSim models) keep their locked coordinates
// at their defaults and their clamped ones in range; their posture prior centres on the coordinates'
// defaults. Their coordinate-dependent translations (a knee's splines) are not scaled.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/summary.h"

namespace mocap {

struct SubjectCalibrationOptions {
  int static_frames = 10;         // Frames sampled evenly from the static trial.
  int rom_frames = 60;            // From the range-of-motion take, when given.
  double marker_noise_m = 0.001;  // sigma above.
  double scale_prior_sd = 0.15;   // Relative.
  double joint_offset_prior_sd_m = 0.02;
  double marker_offset_prior_sd_m = 0.02;
  double static_pose_prior_fraction = 0.1;  // 0: no posture prior.
  double static_pose_prior_sd_rad = 0.2;    // For joints without limits.
  double robust_scale_m = 0.02;
  int max_iterations = 300;
  double max_static_motion_m =
      0.02;  // A static marker that moves more than this (RMS about its mean): error.
  // Per joint: every segment's scale held at these (OpenSim's measured scaling, ik/measured_scaling.h), so
  // that only the joint centres, the marker offsets and the poses are solved. Empty: the scales are solved.
  std::vector<double> segment_scale;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct MarkerCalibrationFigures {
  std::string name;
  double rms_m = 0;           // Over the static frames' fits.
  double offset_moved_m = 0;  // |e_i|.
  int frames = 0;             // Sampled frames that saw it.
};

struct SubjectCalibrationSummary : StageSummary {
  std::vector<double> segment_scale;         // Per joint.
  std::vector<double> joint_offset_moved_m;  // Per joint, |d_j|.
  std::vector<MarkerCalibrationFigures> markers;
  double static_rms_m = 0, rom_rms_m = 0;  // Marker fit over the sampled frames of each take.
  int num_static_frames = 0, num_rom_frames = 0;
  int ceres_iterations = 0;
  std::string BriefReport() const;
};

struct SubjectCalibration {
  KinematicModel model;  // The template with the calibrated offsets.
  SubjectCalibrationSummary summary;
};

// rom may be nullptr. Markers are matched by name (ik/inverse_kinematics.h). Throws mocap::Error (naming
// the static trial and the markers) when the subject moves in the static trial; a static trial without three
// markers of the model in every sampled frame gives a failed summary.
SubjectCalibration CalibrateSubject(const KinematicModel& template_model,
                                    const MarkerTrajectories& static_trial, const MarkerTrajectories* rom,
                                    const SubjectCalibrationOptions& options,
                                    const std::string& static_name = "static trial");

}  // namespace mocap
