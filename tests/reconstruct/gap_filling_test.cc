#include "reconstruct/gap_filling.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reconstruct/trajectory_filter.h"
#include "tests/testing/model_builders.h"

namespace mocap {
namespace {

constexpr double kRateHz = 120;
constexpr double kExactM = 1e-12;  // Noise-free cases the method reproduces exactly, to rounding.

// One marker on a straight line at constant speed, and the trajectories with the given frames removed.
MarkerTrajectories Line(int num_frames) {
  MarkerTrajectories t({"A"}, num_frames, kRateHz);
  for (int f = 0; f < num_frames; ++f) t.Set(f, 0, {{0.01 * f, 1 - 0.002 * f, 0.5}, 0.001, CameraSet{0, 1}});
  return t;
}

void Remove(MarkerTrajectories& t, int marker, int first, int last) {
  for (int f = first; f <= last; ++f) t.SetMissing(f, marker);
}

// A straight line is a natural cubic spline: gap samples land on the line exactly, are marked filled with
// no residual and no cameras, and the samples present before are unchanged.
TEST(GapFilling, SplineFillsAStraightLineExactly) {
  const MarkerTrajectories truth = Line(60);
  MarkerTrajectories t = truth;
  Remove(t, 0, 20, 29);
  const GapFillingSummary summary = FillGaps(t, {});
  EXPECT_TRUE(summary.IsUsable());
  for (int f = 0; f < 60; ++f) {
    ASSERT_TRUE(t.At(f, 0).has_value());
    EXPECT_NEAR((t.At(f, 0)->position_in_world - truth.At(f, 0)->position_in_world).norm(), 0, kExactM);
    const bool removed = f >= 20 && f <= 29;
    EXPECT_EQ(t.At(f, 0)->filled, removed) << "frame " << f;
    if (removed) {
      EXPECT_FALSE(t.At(f, 0)->residual_m.has_value());
      EXPECT_TRUE(t.At(f, 0)->cameras->Empty());
    } else {
      EXPECT_EQ(t.At(f, 0)->residual_m, 0.001);
    }
  }
  ASSERT_EQ(summary.markers.size(), 1u);
  EXPECT_EQ(summary.markers[0].gaps_found, 1);
  EXPECT_EQ(summary.markers[0].gaps_filled_spline, 1);
  EXPECT_EQ(summary.markers[0].samples_filled_spline, 10);
  EXPECT_EQ(summary.total.samples_left, 0);
}

// A smooth curve: the natural spline through 4 samples a side follows a sinusoid of a 1 s period (a marker
// swinging 0.1 m at walking cadence) to well below a millimetre over a 10-frame gap. The cubic's error
// bound (5/384) h^4 max|x''''| with h = 11 frames = 0.092 s and x'''' = 0.1 (2 pi)^4 = 156 m/s^4 is 0.15 mm;
// the natural end conditions 4 samples away add about as much again.
TEST(GapFilling, SplineFollowsASmoothCurve) {
  constexpr double kMaxErrorM = 0.3e-3;
  MarkerTrajectories truth({"A"}, 240, kRateHz);
  for (int f = 0; f < 240; ++f) {
    const double t_s = f / kRateHz;
    truth.Set(f, 0,
              {{0.1 * std::sin(2 * std::numbers::pi * t_s), 0.9, 0.4 * t_s}, std::nullopt, std::nullopt});
  }
  MarkerTrajectories t = truth;
  Remove(t, 0, 100, 109);
  FillGaps(t, {});
  double max_error = 0;
  for (int f = 100; f <= 109; ++f) {
    max_error =
        std::max(max_error, (t.At(f, 0)->position_in_world - truth.At(f, 0)->position_in_world).norm());
  }
  EXPECT_LT(max_error, kMaxErrorM);
  EXPECT_GT(max_error, 0);  // A sinusoid is no cubic: the test measures something.
}

// Never extrapolated: gaps at the start and the end of the take stay open; a gap one frame longer than
// max_spline_gap_frames stays open; each is counted.
TEST(GapFilling, EndsAndLongGapsStayOpen) {
  MarkerTrajectories t = Line(100);
  Remove(t, 0, 0, 2);
  Remove(t, 0, 30, 40);  // 11 frames.
  Remove(t, 0, 60, 69);  // 10 frames.
  Remove(t, 0, 97, 99);
  const GapFillingSummary summary = FillGaps(t, {});
  const MarkerGapFigures& m = summary.markers[0];
  EXPECT_EQ(m.gaps_found, 4);
  EXPECT_EQ(m.gaps_filled_spline, 1);
  EXPECT_EQ(m.gaps_left_at_ends, 2);
  EXPECT_EQ(m.gaps_left_too_long, 1);
  EXPECT_EQ(m.samples_left, 3 + 11 + 3);
  for (int f : {0, 2, 30, 40, 97, 99}) EXPECT_FALSE(t.At(f, 0).has_value()) << "frame " << f;
  EXPECT_TRUE(t.At(65, 0)->filled);
  EXPECT_THAT(summary.BriefReport(), ::testing::HasSubstr("4 gaps"));
}

// A spline with one sample a side is the straight line between them.
TEST(GapFilling, SingleSupportSampleGivesALine) {
  MarkerTrajectories t({"A"}, 5, kRateHz);
  t.Set(1, 0, {{0, 0, 0}, std::nullopt, std::nullopt});
  t.Set(4, 0, {{3, 0, -3}, std::nullopt, std::nullopt});
  FillGaps(t, {});
  EXPECT_FALSE(t.At(0, 0).has_value());
  EXPECT_NEAR((t.At(2, 0)->position_in_world - Eigen::Vector3d(1, 0, -1)).norm(), 0, kExactM);
  EXPECT_NEAR((t.At(3, 0)->position_in_world - Eigen::Vector3d(2, 0, -2)).norm(), 0, kExactM);
}

// Four markers on a rigid body that spins and moves: a marker missing for 100 frames, also at the end of the
// take, is placed exactly from the other three (noise-free: to rounding), where the spline could not go.
TEST(GapFilling, RigidFillPlacesAMarkerFromItsSegment) {
  constexpr int kFrames = 300;
  const std::vector<Eigen::Vector3d> local = {{0.1, 0, 0}, {0, 0.12, 0}, {0, 0, 0.08}, {-0.05, -0.04, 0.03}};
  MarkerTrajectories truth({"A", "B", "C", "D", "far"}, kFrames, kRateHz);
  for (int f = 0; f < kFrames; ++f) {
    const double t_s = f / kRateHz;
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(2 * t_s, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    const Eigen::Vector3d origin(0.8 * t_s, 1 + 0.1 * std::sin(5 * t_s), -0.3 * t_s);
    for (int m = 0; m < 4; ++m) truth.Set(f, m, {r * local[m] + origin, 0.0005, CameraSet{0, 1, 2}});
    truth.Set(f, 4, {origin + Eigen::Vector3d(1, 0, 0), 0.0005, CameraSet{0, 1, 2}});
  }
  MarkerTrajectories t = truth;
  Remove(t, 3, 100, 199);
  Remove(t, 3, 280, kFrames - 1);
  Remove(t, 0, 150, 152);  // Another marker missing inside D's gap: D then has two references left there.
  Remove(t, 4, 100, 199);  // Not in the group: stays open (too long for the spline).
  GapFillingOptions options;
  options.rigid_groups = {{"body", {"A", "B", "C", "D", "not-in-take"}}};
  options.min_rigid_markers = 3;
  const GapFillingSummary summary = FillGaps(t, options);
  for (int f = 100; f < kFrames; ++f) {
    if (f >= 200 && f < 280) continue;
    if (f >= 150 && f <= 152) {
      // Only B and C remain: too few for the rigid fill; the spline closes these 3 frames.
      EXPECT_TRUE(t.At(f, 3)->filled);
      continue;
    }
    ASSERT_TRUE(t.At(f, 3).has_value()) << "frame " << f;
    EXPECT_TRUE(t.At(f, 3)->filled);
    EXPECT_NEAR((t.At(f, 3)->position_in_world - truth.At(f, 3)->position_in_world).norm(), 0, 1e-9)
        << "frame " << f;
  }
  const MarkerGapFigures& d = summary.markers[3];
  EXPECT_EQ(d.gaps_found, 2);
  EXPECT_EQ(d.gaps_filled_rigid, 1);  // The one at the end.
  EXPECT_EQ(d.gaps_filled_mixed, 1);  // Rigid, with a 3-frame hole the spline closed.
  EXPECT_EQ(d.samples_filled_rigid, 97 + 20);
  EXPECT_EQ(d.samples_filled_spline, 3);
  EXPECT_EQ(summary.markers[0].gaps_filled_rigid, 0);  // A's gap: B, C present but D missing -> spline.
  EXPECT_EQ(summary.markers[0].gaps_filled_spline, 1);
  EXPECT_EQ(summary.markers[4].gaps_left_too_long, 1);
  EXPECT_FALSE(t.At(150, 4).has_value());
}

// One group per segment with at least two markers, in the model's marker order; a lone marker has no group.
TEST(GapFilling, RigidGroupsComeFromTheModelsSegments) {
  using testing::MakeJoint;
  std::vector<Marker> markers(5);
  const char* names[] = {"p1", "t1", "p2", "lone", "t2"};
  const int segments[] = {0, 1, 0, 2, 1};
  for (int i = 0; i < 5; ++i) {
    markers[i].name = names[i];
    markers[i].segment = segments[i];
  }
  const KinematicModel model(
      "m",
      {MakeJoint("pelvis", -1, JointType::kFree), MakeJoint("thorax", 0, JointType::kBall),
       MakeJoint("head", 1, JointType::kBall)},
      markers);
  const std::vector<RigidMarkerGroup> groups = RigidGroupsFromModel(model);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].name, "pelvis");
  EXPECT_EQ(groups[0].marker_names, (std::vector<std::string>{"p1", "p2"}));
  EXPECT_EQ(groups[1].name, "thorax");
  EXPECT_EQ(groups[1].marker_names, (std::vector<std::string>{"t1", "t2"}));
}

// Filled samples keep their flag through the filter, and the filter neither fills nor opens gaps.
TEST(GapFilling, FlagsSurviveTheFilter) {
  MarkerTrajectories t = Line(200);
  Remove(t, 0, 50, 55);
  Remove(t, 0, 120, 139);  // Too long: stays a gap.
  FillGaps(t, {});
  FilterTrajectories(t, {});
  for (int f = 0; f < 200; ++f) {
    EXPECT_EQ(t.At(f, 0).has_value(), f < 120 || f >= 140) << "frame " << f;
    if (t.At(f, 0)) {
      EXPECT_EQ(t.At(f, 0)->filled, f >= 50 && f <= 55) << "frame " << f;
    }
  }
}

TEST(GapFilling, RejectsBadOptions) {
  MarkerTrajectories t = Line(10);
  GapFillingOptions options;
  options.spline_support_frames = 0;
  EXPECT_THROW(FillGaps(t, options), std::invalid_argument);
  options = {};
  options.min_rigid_markers = 2;
  EXPECT_THROW(FillGaps(t, options), std::invalid_argument);
  options = {};
  options.max_spline_gap_frames = -1;
  EXPECT_THROW(FillGaps(t, options), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
