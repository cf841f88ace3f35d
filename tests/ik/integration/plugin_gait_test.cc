// Subject calibration of the Plug-in Gait lower-body model (data/models/pig-lower.json) on a real Vicon static
// trial (../shared/data/c3d/btk-plugingait-static), against the joint centres Plug-in Gait computed for it:
// the femur's proximal and origin points (LFEP = hip centre, LFEO = knee centre, 400 mm apart) and the
// tibia's origin (LTIO = ankle centre, 42 mm medial to LANK: half the 70 mm ankle width plus the marker).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/c3d.h"
#include "core/io/model_json.h"
#include "ik/inverse_kinematics.h"
#include "ik/plugin_gait_joint_centres.h"
#include "ik/subject_calibration.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// The file is Z up (Vicon's lab frame): turned to Y up, (x, y, z) -> (x, z, -y).
MarkerTrajectories YUp(MarkerTrajectories markers) {
  for (int f = 0; f < markers.NumFrames(); ++f)
    for (int m = 0; m < markers.NumMarkers(); ++m)
      if (auto& s = markers.At(f, m)) {
        const Eigen::Vector3d p = s->position_in_world;
        s->position_in_world = Eigen::Vector3d(p.x(), p.z(), -p.y());
      }
  return markers;
}

Eigen::Vector3d MeanOf(const MarkerTrajectories& markers, const std::string& name) {
  const int m = *markers.IndexOf(name);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int f = 0; f < markers.NumFrames(); ++f)
    if (const auto& s = markers.At(f, m)) sum += s->position_in_world, ++n;
  return sum / n;
}

// The bound: each fitted hip, knee and ankle centre within 2 cm of Plug-in Gait's. The calibration
// reads the subject's measurements (leg lengths, knee and ankle widths: the PROCESSING group) as Plug-in
// Gait does, and fits the model's joint centres to the centres they give (CalibratePluginGaitSubject). From
// the markers alone (the template's defaults carrying the anthropometry) the centres were 19-27 mm off at
// the hips and ankles: a static never turns a segment about its joint.
constexpr double kJointCentreBoundM = 0.02;

TEST(PluginGait, StaticCalibrationPutsTheJointCentresWherePluginGaitDoes) {
  MOCAP_TEST_DATA_PATH(path, "c3d/btk-plugingait-static/PiG_Calibration3_FF.c3d");
  const C3dFile file = ReadC3d(path);
  const MarkerTrajectories trial = YUp(file.points);
  const KinematicModel pig = ReadModelJson((testing::SourceRoot() / "data/models/pig-lower.json").string());
  // The subject stands with the feet apart (the knees 12 cm further apart than the hips), as Plug-in Gait
  // statics are taken: the posture prior is loosened from its default (0.1 of half a joint's range, 4.5
  // degrees of hip abduction) so that the legs' abduction goes to the hips, not to the hip centres.
  SubjectCalibrationOptions options;
  options.static_pose_prior_fraction = 0.3;
  const SubjectCalibration c =
      CalibratePluginGaitSubject(pig, trial, PluginGaitSubjectFromC3d(file.parameters, path), options, path);
  ASSERT_TRUE(c.summary.IsUsable()) << c.summary.message;
  std::printf("%s", c.summary.BriefReport().c_str());
  // The calibrated model's joint centres at the static's poses, averaged over the trial.
  const InverseKinematics ik = SolveInverseKinematics(c.model, trial, {});
  ASSERT_TRUE(ik.summary.IsUsable()) << ik.summary.message;
  const std::vector<std::pair<std::string, std::string>> centres = {{"l_hip", "LFEP"},   {"l_knee", "LFEO"},
                                                                    {"l_ankle", "LTIO"}, {"r_hip", "RFEP"},
                                                                    {"r_knee", "RFEO"},  {"r_ankle", "RTIO"}};
  for (const auto& [joint, point] : centres) {
    const int j = *c.model.JointIndex(joint);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f = 0; f < trial.NumFrames(); ++f)
      if (ik.frames[f].solved) sum += JointPositionsInWorld(c.model, ik.motion, f)[j], ++n;
    const Eigen::Vector3d ours = sum / n, theirs = MeanOf(trial, point);
    const double error = (ours - theirs).norm();
    std::printf("%-8s vs %s: %.1f mm (%+.1f %+.1f %+.1f)\n", joint.c_str(), point.c_str(), error * 1e3,
                (ours - theirs).x() * 1e3, (ours - theirs).y() * 1e3, (ours - theirs).z() * 1e3);
    EXPECT_LT(error, kJointCentreBoundM) << joint << " vs " << point;
  }
}

// Plug-in Gait's own centres of this trial (LFEP, LFEO, LTIO, ...) against ours from the same markers and the
// PROCESSING group's measurements (ik/plugin_gait_joint_centres.h): the same definitions on the same markers,
// so they agree to the file's float storage (measured: 0.1 um at most).
TEST(PluginGait, JointCentresFromTheMeasurementsAreVicons) {
  MOCAP_TEST_DATA_PATH(path, "c3d/btk-plugingait-static/PiG_Calibration3_FF.c3d");
  const C3dFile file = ReadC3d(path);
  const PluginGaitSubject subject = PluginGaitSubjectFromC3d(file.parameters, path);
  EXPECT_NEAR(subject.leg_length_m[0], 0.920, 1e-9);
  EXPECT_NEAR(subject.knee_width_m[1], 0.102, 1e-9);
  EXPECT_NEAR(subject.ankle_width_m[0], 0.070, 1e-9);
  const MarkerTrajectories trial = YUp(file.points);
  const MarkerTrajectories centres = PluginGaitJointCentres(trial, subject, path);
  const std::vector<std::pair<std::string, std::string>> pairs = {{"LHJC", "LFEP"}, {"LKJC", "LFEO"},
                                                                  {"LAJC", "LTIO"}, {"RHJC", "RFEP"},
                                                                  {"RKJC", "RFEO"}, {"RAJC", "RTIO"}};
  for (const auto& [ours, theirs] : pairs) {
    const Eigen::Vector3d a = MeanOf(centres, ours), b = MeanOf(trial, theirs);
    std::printf("%s vs %s: %.4f mm (%+.4f %+.4f %+.4f)\n", ours.c_str(), theirs.c_str(), (a - b).norm() * 1e3,
                (a - b).x() * 1e3, (a - b).y() * 1e3, (a - b).z() * 1e3);
    EXPECT_LT((a - b).norm(), 1e-5) << ours;
  }
}

}  // namespace
}  // namespace mocap
