// ik/plugin_gait_joint_centres.h — the hip, knee and ankle centres of Vicon's Plug-in Gait lower body from a
// static trial's markers and the subject's measurements, as Plug-in Gait places them, for a subject
// calibration of data/models/pig-lower.json that puts the model's joint centres there (the static's
// measured anthropometry, which the markers alone cannot give: a static never turns a segment about its joint).
//
// Per frame, in millimetres as Plug-in Gait states them (the code works in metres):
// - Pelvis frame: origin at the midpoint of LASI and RASI; y from RASI to LASI; z up, perpendicular to the
//   plane of the ASIS and the PSIS midpoint (SACR when there are no PSIS markers); x = y × z, forward.
// - Hip centres (Davis et al. 1991, Plug-in Gait's constants): with C = 0.115 LegLength - 15.3,
//   theta = 0.5 rad, beta = 0.314 rad, aa = InterAsisDistance / 2 (the ASIS markers' distance when not
//   measured), mm = MarkerDiameter / 2 and AsisTrocanterDistance (0.1288 LegLength - 48.56 when not
//   measured), each side with its own leg length:
//     x = C cos(theta) sin(beta) - (AsisTrocanterDistance + mm) cos(beta)
//     y = ±(aa - C sin(theta))                      (+ left, - right)
//     z = -C cos(theta) cos(beta) - (AsisTrocanterDistance + mm) sin(beta)
// - Knee centre (the chord function): the point at KneeOffset = (KneeWidth + MarkerDiameter) / 2 from KNE,
//   in the plane of the hip centre, THI and KNE, with the hip centre - knee centre - KNE angle a right angle,
//   on the side of the hip-KNE line away from THI.
// - Ankle centre: the same from the knee centre, TIB and ANK with AnkleOffset = (AnkleWidth +
//   MarkerDiameter) / 2. Tibial torsion and the thigh and shank rotation offsets are taken as zero (an error
//   when the measurements give others).
// A frame that lacks a marker a centre needs has no sample of that centre (nor of the centres after it).
#pragma once

#include <array>
#include <string>

#include "core/io/c3d_parameters.h"
#include "core/marker_trajectories.h"
#include "ik/subject_calibration.h"

namespace mocap {

struct PluginGaitSubject {  // Metres; index 0 left, 1 right.
  std::array<double, 2> leg_length_m{0, 0};
  std::array<double, 2> knee_width_m{0, 0};
  std::array<double, 2> ankle_width_m{0, 0};
  std::array<double, 2> asis_trochanter_m{0, 0};  // 0: from the leg length.
  double inter_asis_m = 0;                        // 0: from the ASIS markers.
  double marker_diameter_m = 0.014;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

// From a C3D's PROCESSING group (Vicon's subject parameters, millimetres): LLegLength, RLegLength,
// LKneeWidth, RKneeWidth, LAnkleWidth, RAnkleWidth required; LAsisTrocanterDistance, RAsisTrocanterDistance,
// InterAsisDistance and MarkerDiameter when present and positive. Nonzero LTibialTorsion, RTibialTorsion,
// L/RThighRotation or L/RShankRotation: an error (not modelled). Errors name the file and the parameter.
PluginGaitSubject PluginGaitSubjectFromC3d(const C3dParameterTree& parameters, const std::string& file);

// The centres per frame of `markers`, as points LHJC, RHJC, LKJC, RKJC, LAJC, RAJC at the markers' rate.
// Needs LASI, RASI and LPSI + RPSI or SACR, and per side THI, KNE, TIB, ANK (L or R prefixed): a marker
// the take lacks altogether is a mocap::Error naming it and `source_name`.
MarkerTrajectories PluginGaitJointCentres(const MarkerTrajectories& markers, const PluginGaitSubject& subject,
                                          const std::string& source_name);

// A subject calibration (ik/subject_calibration.h) of a model with Plug-in Gait's joints (l_hip, l_knee,
// l_ankle, r_hip, r_knee, r_ankle: data/models/pig-lower.json) whose joint centres are also fitted to
// Plug-in Gait's: each centre is a target of weight 1, like a marker, for a point held at its joint (a marker
// at offset 0 on the joint's segment, placement SD 1 um). The calibrated model has the template's markers
// only; the summary's markers list the centres after them (their static RMS: how far the fitted centres lie
// from Plug-in Gait's). A model without those joints is a mocap::Error naming the joint.
SubjectCalibration CalibratePluginGaitSubject(const KinematicModel& template_model,
                                              const MarkerTrajectories& static_trial,
                                              const PluginGaitSubject& subject,
                                              const SubjectCalibrationOptions& options,
                                              const std::string& static_name);

}  // namespace mocap
