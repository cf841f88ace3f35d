#include "sim/subject.h"

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "tests/testing/test_data.h"

namespace mocap::sim {
namespace {

double DistanceToCapsuleAxis(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Smallest clearance between any marker's surface and any capsule surface at the rest pose.
double MinClearanceM(const KinematicModel& model) {
  const Motion rest(model.JointNames(), 1, 1.0);
  const auto poses = SegmentPosesInWorld(model, rest, 0);
  const auto markers = MarkerPositionsInWorld(model, poses);
  double clearance = 1e9;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    for (int j = 0; j < model.NumJoints(); ++j) {
      const auto& c = model.joint(j).capsule;
      if (!c) continue;
      const double d =
          DistanceToCapsuleAxis(markers[i], poses[j] * c->from_in_segment, poses[j] * c->to_in_segment);
      clearance = std::min(clearance, d - c->radius_m - 0.5 * model.marker(i).diameter_m);
    }
  }
  return clearance;
}

TEST(FullbodyModel, HasTheDocumentedChainAndMarkerSet) {
  const KinematicModel model = testing::FullBody();
  EXPECT_EQ(model.NumJoints(), 23);
  EXPECT_EQ(model.NumMarkers(), 40);
  EXPECT_EQ(model.joint(0).type, JointType::kFree);
  for (const char* name : {"pelvis", "lumbar", "thorax", "neck", "head", "l_clavicle", "r_shoulder",
                           "l_elbow", "r_forearm", "l_wrist", "r_hip", "l_knee", "r_ankle", "l_toes"}) {
    EXPECT_TRUE(model.JointIndex(name).has_value()) << name;
  }
  EXPECT_EQ(model.joint(*model.JointIndex("l_knee")).type, JointType::kHinge);
  EXPECT_EQ(model.joint(*model.JointIndex("r_elbow")).type, JointType::kHinge);
  EXPECT_EQ(model.joint(*model.JointIndex("l_hip")).type, JointType::kBall);
  for (int j = 1; j < model.NumJoints(); ++j)
    EXPECT_FALSE(model.joint(j).limits_rad.empty()) << model.joint(j).name;
  for (const Marker& m : model.markers()) EXPECT_DOUBLE_EQ(m.diameter_m, 0.014) << m.name;
}

TEST(FullbodyModel, MarkersSitOutsideEveryCapsuleAtRest) {
  // Markers on the skin: a marker inside a capsule would never be occluded correctly.
  constexpr double kMinClearanceM = 0.0;
  EXPECT_GT(MinClearanceM(testing::FullBody()), kMinClearanceM);
}

TEST(FullbodyModel, StandsAboutOneSeventyFiveTall) {
  const KinematicModel model = testing::FullBody();
  const Motion rest(model.JointNames(), 1, 1.0);
  const auto poses = SegmentPosesInWorld(model, rest, 0);
  const auto markers = MarkerPositionsInWorld(model, poses);
  double top = -1e9, bottom = 1e9;
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (const auto& c = model.joint(j).capsule) {
      top = std::max({top, (poses[j] * c->from_in_segment).y() + c->radius_m,
                      (poses[j] * c->to_in_segment).y() + c->radius_m});
      bottom = std::min({bottom, (poses[j] * c->from_in_segment).y() - c->radius_m,
                         (poses[j] * c->to_in_segment).y() - c->radius_m});
    }
  }
  EXPECT_NEAR(top - bottom, 1.75, 0.08);
}

TEST(Subject, DefaultVariationScalesSegmentsAndMovesMarkers) {
  const KinematicModel model = testing::FullBody();
  SubjectOptions options;
  options.segment_length_variation = 0.1;
  options.marker_offset_variation_m = 0.02;
  const Subject subject = MakeSubject(model, options, 7);
  double lo = 2, hi = 0;
  for (double s : subject.segment_scale) lo = std::min(lo, s), hi = std::max(hi, s);
  EXPECT_GE(lo, 0.9);
  EXPECT_LE(hi, 1.1);
  EXPECT_GT(hi - lo, 0.05);  // 23 draws from [0.9, 1.1] spread this far with overwhelming probability.
  // Left and right share their factor.
  EXPECT_EQ(subject.segment_scale[*model.JointIndex("l_knee")],
            subject.segment_scale[*model.JointIndex("r_knee")]);
  // Marker displacement beyond the scaling: at most 2 cm, unless pushed out of the capsule (then a few mm
  // more).
  constexpr double kMaxDisplacementM = 0.02 + 0.01;
  double largest = 0;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    const Marker& m = subject.model.marker(i);
    const double d =
        (m.offset_in_segment - model.marker(i).offset_in_segment * subject.segment_scale[m.segment]).norm();
    largest = std::max(largest, d);
    EXPECT_LE(d, kMaxDisplacementM) << m.name;
  }
  EXPECT_GT(largest, 0.01);
  // The thigh of the subject differs from the template's.
  const int knee = *model.JointIndex("l_knee");
  EXPECT_NE(subject.model.joint(knee).offset_in_parent.y(), model.joint(knee).offset_in_parent.y());
}

TEST(Subject, SameSeedSameSubjectOtherSeedOtherSubject) {
  const KinematicModel model = testing::FullBody();
  SubjectOptions options;
  options.segment_length_variation = 0.1;
  options.marker_offset_variation_m = 0.02;
  const Subject a = MakeSubject(model, options, 3), b = MakeSubject(model, options, 3),
                c = MakeSubject(model, options, 4);
  EXPECT_EQ(a.segment_scale, b.segment_scale);
  EXPECT_EQ(a.model.marker(5).offset_in_segment, b.model.marker(5).offset_in_segment);
  EXPECT_NE(a.segment_scale, c.segment_scale);
}

TEST(Subject, NoVariationReproducesTheTemplate) {
  const KinematicModel model = testing::FullBody();
  const Subject subject = MakeSubject(model, {}, 1);
  for (int i = 0; i < model.NumMarkers(); ++i) {
    EXPECT_EQ(subject.model.marker(i).offset_in_segment, model.marker(i).offset_in_segment);
  }
  EXPECT_FALSE(subject.HasSoftTissue());
}

TEST(Subject, SoftTissueMovesMarkersSmoothlyByAFewMillimetres) {
  SubjectOptions options;
  options.soft_tissue_amplitude_m = 0.004;
  const Subject subject = MakeSubject(testing::FullBody(), options, 2);
  double largest = 0, largest_step = 0;
  for (int f = 0; f < 240; ++f) {
    const Eigen::Vector3d o = subject.SoftTissueOffset(3, f / 120.0);
    largest = std::max(largest, o.lpNorm<Eigen::Infinity>());
    largest_step = std::max(largest_step, (o - subject.SoftTissueOffset(3, (f + 1) / 120.0)).norm());
  }
  EXPECT_LE(largest, 0.004 + 1e-12);
  EXPECT_GT(largest, 0.003);
  // Smooth: per-frame change bounded by amplitude * 2 pi f_max / rate * sqrt(3).
  EXPECT_LT(largest_step, 0.004 * 2 * 3.1416 * 1.8 / 120 * 1.8);
}

TEST(Subject, RejectsBadOptions) {
  SubjectOptions options;
  options.segment_length_variation = 0.7;
  EXPECT_THROW(MakeSubject(testing::FullBody(), options, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::sim
