// The pose fit, the template fit and track naming on the full-body model, from the simulator's subjects and
// motions directly (no cameras): exact marker positions, with noise where stated.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "reconstruct/model_pose_fit.h"
#include "reconstruct/template_fit.h"
#include "reconstruct/track_labelling.h"
#include "sim/procedural_motions.h"
#include "sim/subject.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// A subject as the built-in scenarios make it: segments +-10%, markers up to 2 cm off the template's places.
sim::Subject VariedSubject(std::uint64_t seed) {
  sim::SubjectOptions options;
  options.segment_length_variation = 0.1;
  options.marker_offset_variation_m = 0.02;
  return sim::MakeSubject(testing::FullBody(), options, seed);
}

std::vector<Eigen::Vector3d> MarkersAt(const KinematicModel& model, const Motion& motion, int frame) {
  return MarkerPositionsInWorld(model, SegmentPosesInWorld(model, motion, frame));
}

// The model's own markers in a walking pose are found again from a start 0.2 rad off in every joint, to the
// noise: 1 mm per axis on 40 markers.
TEST(ModelPoseFit, RecoversAPoseFromItsMarkers) {
  const KinematicModel model = testing::FullBody();
  const Motion walk = sim::Walk(model, {}, 120);
  Eigen::VectorXd q_true = Neutral(model);
  // The configuration of frame 40 by fitting the exact markers is the test's subject; the truth is its FK.
  const std::vector<Eigen::Vector3d> truth = MarkersAt(model, walk, 40);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1e-3);
  std::vector<std::optional<Eigen::Vector3d>> targets;
  for (const Eigen::Vector3d& x : truth)
    targets.push_back(x + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv(), 0.2);
  v.head(3) = SegmentPosesInWorld(model, walk, 40)[0].translation;  // The root near the subject.
  const Eigen::VectorXd start = Integrate(model, q_true, v);
  const ModelPoseFit fit = FitModelPose(model, targets, start, {}, {});
  const std::vector<Eigen::Vector3d> x = ScaledMarkerPositions(model, fit.q, {});
  double sum_sq = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sum_sq += (x[i] - truth[i]).squaredNorm();
  // 40 markers x 3 axes of 1 mm noise, about 52 degrees of freedom absorbed: the fit is closer to the truth
  // than the targets are (sqrt(3) mm), and nowhere near a wrong pose (centimetres).
  EXPECT_LT(std::sqrt(sum_sq / x.size()), 1.5e-3);
  EXPECT_EQ(fit.num_targets, model.NumMarkers());
}

// A varied subject's static markers, turned to a random heading and moved, shuffled, with two ghosts and one
// marker missing: the template finds every present marker's point and reports the missing one.
TEST(TemplateFit, PlacesEveryMarkerOfAVariedSubject) {
  const KinematicModel model = testing::FullBody();
  for (std::uint64_t seed : {1, 2, 3}) {
    const sim::Subject subject = VariedSubject(seed);
    const Motion standing = sim::StaticPose(subject.model, {}, 120);
    std::vector<Eigen::Vector3d> markers = MarkersAt(subject.model, standing, 0);
    const Eigen::AngleAxisd heading(0.7 + 2.1 * seed, Eigen::Vector3d::UnitY());
    const Eigen::Vector3d shift(0.8 * seed, 0, -0.5);
    for (Eigen::Vector3d& x : markers) x = heading * x + shift;
    const int missing = 10 + static_cast<int>(seed);
    std::vector<Eigen::Vector3d> cloud;
    std::vector<int> marker_of_point;
    std::mt19937 rng(seed);
    std::vector<int> order(markers.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (int i : order) {
      if (i == missing) continue;
      cloud.push_back(markers[i]);
      marker_of_point.push_back(i);
    }
    for (const Eigen::Vector3d& ghost : {Eigen::Vector3d(0.4, 1.2, 0.3), Eigen::Vector3d(-0.3, 0.2, 0.4)}) {
      cloud.push_back(heading * ghost + shift);
      marker_of_point.push_back(-1);
    }
    TemplateFitOptions options;
    options.fit_segment_scales = true;
    const TemplateFit fit = FitTemplateToCloud(model, cloud, {}, options);
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (i == missing) {
        EXPECT_EQ(fit.point_of_marker[i], -1) << model.marker(i).name;
        continue;
      }
      ASSERT_GE(fit.point_of_marker[i], 0) << model.marker(i).name << " seed " << seed;
      EXPECT_EQ(marker_of_point[fit.point_of_marker[i]], i) << model.marker(i).name << " seed " << seed;
    }
    EXPECT_EQ(fit.unplaced, std::vector<std::string>{model.marker(missing).name});
    // The subject template puts every placed marker where it was seen, at the fitted pose.
    const KinematicModel subject_template = SubjectTemplate(model, cloud, fit);
    const std::vector<Eigen::Vector3d> x = ScaledMarkerPositions(subject_template, fit.q, {});
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (i == missing) continue;
      EXPECT_LT((x[i] - markers[i]).norm(), 1e-9);
    }
  }
}

// Tracks cut from a walk's true markers (every marker in two to four pieces, one piece a fresh track after a
// gap), with a ghost track: every piece is named after its marker, the ghost is left unnamed, and the named
// trajectories are the truth wherever a piece was.
// A varied subject's walk, with the subject's template as its static trial gives it.
struct WalkWithTemplate {
  KinematicModel model = testing::FullBody();
  sim::Subject subject = VariedSubject(5);
  Motion walk = sim::Walk(subject.model, {}, 120);
  TemplateFit fit;
  KinematicModel subject_template;
  WalkWithTemplate() {
    const std::vector<Eigen::Vector3d> static_markers =
        MarkersAt(subject.model, sim::StaticPose(subject.model, {}, 120), 0);
    TemplateFitOptions options;
    options.fit_segment_scales = true;
    fit = FitTemplateToCloud(model, static_markers, {}, options);
    subject_template = SubjectTemplate(model, static_markers, fit);
  }
};

TEST(TrackLabelling, NamesTheTracksOfAWalk) {
  const WalkWithTemplate w;
  const KinematicModel& model = w.model;
  const sim::Subject& subject = w.subject;
  const Motion& walk = w.walk;
  const TemplateFit& fit = w.fit;
  const KinematicModel& subject_template = w.subject_template;
  ASSERT_TRUE(fit.unplaced.empty());

  const int num_frames = walk.NumFrames();
  std::mt19937 rng(11);
  std::vector<std::string> track_names;
  std::vector<int> truth_of_track;
  struct Piece {
    int marker, first, last;
  };
  std::vector<Piece> pieces;
  for (int m = 0; m < model.NumMarkers(); ++m) {
    int first = 0;
    const int cuts = 1 + static_cast<int>(rng() % 3);
    for (int c = 0; c <= cuts && first < num_frames; ++c) {
      const int last = c == cuts ? num_frames - 1 : std::min(num_frames - 1, first + 40 + int(rng() % 200));
      pieces.push_back({m, first, last});
      first = last + 1 + static_cast<int>(rng() % 8);  // A gap of 1-8 frames between pieces.
    }
  }
  MarkerTrajectories tracks = [&] {
    std::vector<std::string> names;
    for (std::size_t p = 0; p <= pieces.size(); ++p) names.push_back("T" + std::to_string(p));
    return MarkerTrajectories(names, num_frames, 120);
  }();
  auto sample = [](const Eigen::Vector3d& x) {
    MarkerSample s;
    s.position_in_world = x;
    return s;
  };
  const Eigen::Vector3d ghost_offset(0.3, 0.2, 0.3);
  for (int f = 0; f < num_frames; ++f) {
    const std::vector<Eigen::Vector3d> x = MarkersAt(subject.model, walk, f);
    for (std::size_t p = 0; p < pieces.size(); ++p)
      if (f >= pieces[p].first && f <= pieces[p].last) tracks.Set(f, p, sample(x[pieces[p].marker]));
    if (f >= 100 && f < 130) tracks.Set(f, pieces.size(), sample(x[0] + ghost_offset));  // A ghost track.
  }
  const TrackLabelling l = LabelTracks(tracks, subject_template, fit.q, {});
  ASSERT_TRUE(l.summary.IsUsable()) << l.summary.message;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    EXPECT_EQ(l.marker_of_track[p], pieces[p].marker) << "piece " << p << " from frame " << pieces[p].first;
  EXPECT_EQ(l.marker_of_track[pieces.size()], -1) << "the ghost";
  EXPECT_EQ(l.summary.num_unnamed_samples, 30);
  EXPECT_TRUE(l.summary.never_named.empty());
}

// A track born where another marker is (the left toe's blob merged with the right toe's as the feet pass,
// then following the right toe) is first named after the left toe; once it and the left toe part, the name
// is withdrawn and the track named after the right toe, and the left toe's next track takes its name back.
TEST(TrackLabelling, AWrongNameGivenAtBirthIsWithdrawn) {
  const WalkWithTemplate w;
  const KinematicModel& model = w.model;
  const Motion& walk = w.walk;
  const int ltoe = *model.MarkerIndex("LTOE"), rtoe = *model.MarkerIndex("RTOE");
  const int num_frames = walk.NumFrames(), m = model.NumMarkers();
  // Tracks 0..m-1: every marker whole, but LTOE and RTOE end at frame 100; m: LTOE again from frame 104;
  // m + 1: the trap, from frame 101, at LTOE for 3 frames, then on RTOE. Five head and arm markers also end
  // at frame 100, so that the labelling's seed (a frame where 90% of the most tracks are present) is before
  // the trap's birth and the trap is first named there, after the left toe.
  std::set<int> ends = {ltoe, rtoe};
  for (const char* name : {"LFHD", "RFHD", "LBHD", "RBHD", "LELB"}) ends.insert(*model.MarkerIndex(name));
  std::vector<std::string> names;
  for (int t = 0; t < m + 2; ++t) names.push_back("T" + std::to_string(t));
  MarkerTrajectories tracks(names, num_frames, 120);
  auto sample = [](const Eigen::Vector3d& x) {
    MarkerSample s;
    s.position_in_world = x;
    return s;
  };
  for (int f = 0; f < num_frames; ++f) {
    const std::vector<Eigen::Vector3d> x = MarkersAt(w.subject.model, walk, f);
    for (int t = 0; t < m; ++t)
      if (!ends.contains(t) || f <= 100) tracks.Set(f, t, sample(x[t]));
    if (f >= 104) tracks.Set(f, m, sample(x[ltoe]));
    if (f >= 101) tracks.Set(f, m + 1, sample(x[f <= 103 ? ltoe : rtoe]));
  }
  const TrackLabelling l = LabelTracks(tracks, w.subject_template, w.fit.q, {});
  ASSERT_TRUE(l.summary.IsUsable()) << l.summary.message;
  EXPECT_GE(l.summary.num_names_withdrawn, 1);
  EXPECT_EQ(l.marker_of_track[m + 1], rtoe) << "the trap";
  EXPECT_EQ(l.marker_of_track[m], ltoe) << "the left toe's next track";
  for (int t = 0; t < m; ++t) EXPECT_EQ(l.marker_of_track[t], t) << names[t];
}

// Three tracks (a wand's markers, say) against the model's dozens of markers: not this marker set. The
// labelling fails, naming the counts, instead of giving three points body names.
TEST(TrackLabelling, FailsOnATakeWithFarFewerPointsThanMarkers) {
  const KinematicModel model = testing::FullBody();
  const sim::Subject subject = VariedSubject(5);
  const Motion standing = sim::StaticPose(subject.model, {}, 120);
  const std::vector<Eigen::Vector3d> static_markers = MarkersAt(subject.model, standing, 0);
  TemplateFitOptions options;
  options.fit_segment_scales = true;
  const TemplateFit fit = FitTemplateToCloud(model, static_markers, {}, options);
  const KinematicModel subject_template = SubjectTemplate(model, static_markers, fit);
  constexpr int kNumFrames = 50, kNumPoints = 3;
  MarkerTrajectories tracks({"T0", "T1", "T2"}, kNumFrames, 120);
  for (int f = 0; f < kNumFrames; ++f)
    for (int t = 0; t < kNumPoints; ++t) {
      MarkerSample s;
      s.position_in_world = static_markers[t] + Eigen::Vector3d(0.001 * f, 0, 0);
      tracks.Set(f, t, s);
    }
  const TrackLabelling l = LabelTracks(tracks, subject_template, fit.q, {});
  EXPECT_FALSE(l.summary.IsUsable());
  EXPECT_NE(l.summary.message.find("3.0 points per frame"), std::string::npos) << l.summary.message;
  EXPECT_EQ(l.summary.num_named_tracks, 0);
}

}  // namespace
}  // namespace mocap
