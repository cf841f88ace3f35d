// Subject calibration and inverse kinematics against the simulator's truth: a subject whose segments differ
// from the template by up to 10% and whose markers sit up to 2 cm from the template's places, 1 mm marker
// noise (the acceptance).
#include "ik/subject_calibration.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "ik/inverse_kinematics.h"
#include "sim/motion_modifiers.h"
#include "sim/procedural_motions.h"
#include "sim/subject.h"
#include "tests/ik/simulated_markers.h"

namespace mocap {
namespace {

using testing::FullBody;
using testing::MarkersOf;
using testing::Observed;

double AngleRmsDeg(const KinematicModel& model, const Motion& estimate, const Motion& truth) {
  double sum = 0;
  long long n = 0;
  for (int f = 0; f < truth.NumFrames(); ++f)
    for (int j = 0; j < truth.NumJoints(); ++j) {
      if (!Observed(model, j)) continue;
      const double a = estimate.LocalRotation(f, j).angularDistance(truth.LocalRotation(f, j)) * 180 / M_PI;
      sum += a * a, ++n;
    }
  return std::sqrt(sum / n);
}

struct Session {
  sim::Subject subject;
  Motion standing, rom, walk;
};

// static_abduction_deg: the static trial's shoulder abduction (the protocol's, data/models/fullbody.json, is
// the simulator's default of 15 degrees).
Session MakeSession(std::uint64_t seed,
                    double static_abduction_deg = sim::StaticOptions{}.arm_abduction_deg) {
  sim::SubjectOptions options;
  options.segment_length_variation = 0.1;
  options.marker_offset_variation_m = 0.02;
  Session s{sim::MakeSubject(FullBody(), options, seed), {}, {}, {}};
  sim::StaticOptions standing;
  standing.arm_abduction_deg = static_abduction_deg;
  s.standing = sim::StaticPose(s.subject.model, standing, 120);
  sim::RangeOfMotionOptions rom;
  rom.joints = {"l_hip",      "r_hip",   "l_knee",  "r_knee", "l_shoulder",
                "r_shoulder", "l_elbow", "r_elbow", "lumbar", "neck"};
  rom.seconds_per_axis = 1.5;
  s.rom = sim::RangeOfMotion(s.subject.model, s.standing, rom);
  s.walk = sim::Walk(s.subject.model, {}, 120);
  return s;
}

// Per-joint RMS of the geodesic angle, printed.
void PrintPerJoint(const KinematicModel& model, const Motion& estimate, const Motion& truth) {
  for (int j = 0; j < model.NumJoints(); ++j) {
    double sum = 0;
    for (int f = 0; f < truth.NumFrames(); ++f) {
      const double a = estimate.LocalRotation(f, j).angularDistance(truth.LocalRotation(f, j)) * 180 / M_PI;
      sum += a * a;
    }
    std::printf(" %s %.2f", model.joint(j).name.c_str(), std::sqrt(sum / truth.NumFrames()));
  }
  std::printf("\n");
}

struct WalkFigures {
  double angle_rms_deg = 0, true_subject_angle_rms_deg = 0, marker_rms_m = 0, true_subject_marker_rms_m = 0;
};

// Calibrates the subject on the session's static and range of motion (1 mm noise), then solves the walk's
// angles from 1 mm noisy markers with the calibrated and with the true subject.
WalkFigures CalibrateAndSolveTheWalk(const Session& s) {
  const KinematicModel model = FullBody();
  const MarkerTrajectories standing = MarkersOf(s.subject.model, s.standing, 1e-3, 1);
  const MarkerTrajectories rom = MarkersOf(s.subject.model, s.rom, 1e-3, 2);
  const SubjectCalibration c = CalibrateSubject(model, standing, &rom, {});
  EXPECT_TRUE(c.summary.IsUsable()) << c.summary.message;
  std::printf("%s", c.summary.BriefReport().c_str());
  double worst_joint = 0, worst_marker = 0;
  for (int j = 1; j < model.NumJoints(); ++j)
    worst_joint = std::max(
        worst_joint, (c.model.joint(j).offset_in_parent - s.subject.model.joint(j).offset_in_parent).norm());
  for (int i = 0; i < model.NumMarkers(); ++i)
    worst_marker =
        std::max(worst_marker,
                 (c.model.marker(i).offset_in_segment - s.subject.model.marker(i).offset_in_segment).norm());
  std::printf("worst joint offset error %.2f mm, worst marker offset error %.2f mm\n", worst_joint * 1e3,
              worst_marker * 1e3);
  const MarkerTrajectories walk = MarkersOf(s.subject.model, s.walk, 1e-3, 3);
  const InverseKinematics ik = SolveInverseKinematics(c.model, walk, {});
  const InverseKinematics ik_true = SolveInverseKinematics(s.subject.model, walk, {});
  const WalkFigures w{AngleRmsDeg(model, ik.motion, s.walk), AngleRmsDeg(model, ik_true.motion, s.walk),
                      ik.summary.rms_m, ik_true.summary.rms_m};
  std::printf("walk: angles RMS %.3f deg (true subject %.3f), markers RMS %.3f mm (true subject %.3f)\n",
              w.angle_rms_deg, w.true_subject_angle_rms_deg, w.marker_rms_m * 1e3,
              w.true_subject_marker_rms_m * 1e3);
  PrintPerJoint(model, ik.motion, s.walk);
  return w;
}

// The acceptance: a subject who stands as the protocol asks. The true subject gives this marker
// set's noise floor (about 1 degree); the calibrated one about 1.6 degrees, most of the difference at the
// shoulders, whose static posture the prior holds only loosely (a tenth of half their range, 10 degrees).
TEST(SubjectCalibration, StaticAndRangeOfMotionGiveTheSubjectsAngles) {
  const WalkFigures w = CalibrateAndSolveTheWalk(MakeSession(7));
  EXPECT_LT(w.true_subject_angle_rms_deg, 2.0);
  EXPECT_LT(w.angle_rms_deg, 2.0);
  // Markers: 1 mm per axis is 1.73 mm in 3-D, less the ~50 degrees of freedom each frame absorbs (1.36 mm
  // with the true subject); the bound is 1.5 mm.
  EXPECT_LT(w.marker_rms_m, 1.5e-3);
  EXPECT_LT(w.true_subject_marker_rms_m, 1.5e-3);
}

// A subject who stands with the arms 10 degrees further from the body than the protocol says: the posture
// prior (10 degrees SD at the shoulder) and the markers share the difference, about half of it a bias of both
// shoulders, 2 of the 22 observed joints: sqrt(2 * 5^2 / 22) = 1.5 degrees in quadrature with the 1.6 above,
// 2.2 degrees; measured 1.9.
TEST(SubjectCalibration, AStaticPostureOffTheProtocolBiasesTheShoulders) {
  const WalkFigures w = CalibrateAndSolveTheWalk(MakeSession(7, sim::StaticOptions{}.arm_abduction_deg + 10));
  EXPECT_LT(w.angle_rms_deg, 2.5);
  EXPECT_LT(w.marker_rms_m, 1.5e-3);
}

// A subject who moves in the static trial is an error naming the markers.
TEST(SubjectCalibration, AMovingStaticTrialIsAnError) {
  const KinematicModel model = FullBody();
  const Session s = MakeSession(8);
  try {
    CalibrateSubject(model, MarkersOf(s.subject.model, s.walk, 0, 1), nullptr, {}, "walk.c3d");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk.c3d"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LHEE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
