// Gap filling and filtering against the simulator's true marker trajectories of a walk: gaps of known lengths
// cut out of noisy truth, filled, and compared with the truth they replaced.
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reconstruct/gap_filling.h"
#include "reconstruct/trajectory_filter.h"
#include "sim/scenario.h"
#include "sim/session.h"

namespace mocap {
namespace {

constexpr double kNoiseM = 0.5e-3;  // Per axis, what a lab's reconstruction leaves.

struct Walk {
  MarkerTrajectories truth;
  KinematicModel model;
};

// Six steps of walking (5.4 s at 120 Hz, 40 markers), with the built-ins' varied subject; no calibration
// captures and few cameras: only the true marker trajectories are used.
const Walk& TheWalk() {
  static const Walk walk = [] {
    const nlohmann::json scenario = {
        {"seed", 3},
        {"subject", {{"segment_length_variation", 0.1}, {"marker_offset_variation_m", 0.02}}},
        {"rig", {{"num_cameras", 4}, {"image_size_px", {640, 480}}, {"fx_px", {480, 520}}}},
        {"wand", {{"enabled", false}}},
        {"lframe", {{"enabled", false}}},
        {"takes", {{{"name", "walk"}, {"motion", {{"type", "walk"}, {"num_steps", 6}}}}}}};
    sim::SimulationOptions quiet;
    quiet.show_progress = false;
    const sim::SimulatedSession session =
        sim::SimulateSession(sim::ScenarioFromJson(scenario, "test", ""), quiet);
    return Walk{session.takes.at(0).capture.markers, session.takes.at(0).model};
  }();
  return walk;
}

MarkerTrajectories WithNoise(const MarkerTrajectories& truth, double sigma_m, std::uint64_t seed) {
  MarkerTrajectories t = truth;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, sigma_m);
  for (int f = 0; f < t.NumFrames(); ++f) {
    for (int m = 0; m < t.NumMarkers(); ++m) {
      if (!t.At(f, m)) continue;
      for (int k = 0; k < 3; ++k) t.At(f, m)->position_in_world[k] += noise(rng);
    }
  }
  return t;
}

using Removed = std::map<int, std::vector<std::pair<int, int>>>;  // Gap length -> (frame, marker).

// Cuts gaps of each length out of every marker at random places, kept apart by more than the spline's
// support and away from the take's ends.
Removed CutGaps(MarkerTrajectories& t, const std::vector<int>& lengths, const std::vector<int>& markers,
                std::uint64_t seed) {
  constexpr int kSeparation = 12;
  std::mt19937_64 rng(seed);
  Removed removed;
  for (int m : markers) {
    std::set<int> taken;
    for (int length : lengths) {
      for (int attempt = 0; attempt < 100; ++attempt) {
        std::uniform_int_distribution<int> start(kSeparation, t.NumFrames() - kSeparation - length);
        const int first = start(rng);
        bool free = true;
        for (int f = first - kSeparation; f < first + length + kSeparation && free; ++f)
          free = !taken.count(f);
        if (!free) continue;
        for (int f = first; f < first + length; ++f) {
          taken.insert(f);
          t.SetMissing(f, m);
          removed[length].emplace_back(f, m);
        }
        break;
      }
    }
  }
  return removed;
}

double RmsError(const MarkerTrajectories& filled, const MarkerTrajectories& truth,
                const std::vector<std::pair<int, int>>& samples) {
  double sum = 0;
  for (auto [f, m] : samples) {
    sum += (filled.At(f, m)->position_in_world - truth.At(f, m)->position_in_world).squaredNorm();
  }
  return std::sqrt(sum / samples.size());
}

std::vector<int> AllMarkers(const MarkerTrajectories& t) {
  std::vector<int> all(t.NumMarkers());
  for (int m = 0; m < t.NumMarkers(); ++m) all[m] = m;
  return all;
}

// Sum of squared weights with which the spline fill of frame `offset` of a gap of `length` frames takes the
// support samples (4 a side): the fill is linear in them, so noise of sigma per axis leaves it with
// sigma * sqrt(this).
double SplineNoiseGain(int length, int offset) {
  const int support = GapFillingOptions{}.spline_support_frames;
  double sum = 0;
  for (int i = 0; i < 2 * support; ++i) {
    MarkerTrajectories t({"A"}, 2 * support + length, 120);
    for (int f = 0; f < t.NumFrames(); ++f) {
      if (f >= support && f < support + length) continue;
      const int index = f < support ? f : f - length;
      t.Set(f, 0, {{index == i ? 1.0 : 0.0, 0, 0}, std::nullopt, std::nullopt});
    }
    FillGaps(t, {});
    const double w = t.At(support + offset, 0)->position_in_world.x();
    sum += w * w;
  }
  return sum;
}

// Spline fill: per gap length, the RMS error against truth is the interpolation error of the path (measured
// on noise-free truth with the same gaps) and the noise the fill carries over (sigma x the spline's weights,
// computed exactly from impulses), added in quadrature. The noisy fill's RMS must stay within 15% of that
// prediction (about 40 markers x 1 gap of L samples each: the RMS of >= 120 squared errors scatters by
// < 10%), and the noise-free error grows with the gap as a cubic's error does (~ L^4 for short gaps).
TEST(FillTruth, SplineErrorGrowsWithGapLengthAsPredicted) {
  const Walk& walk = TheWalk();
  const std::vector<int> lengths = {1, 2, 3, 5, 8, 10};
  MarkerTrajectories clean = walk.truth, noisy = WithNoise(walk.truth, kNoiseM, 11);
  const Removed removed = CutGaps(clean, lengths, AllMarkers(clean), 5);
  CutGaps(noisy, lengths, AllMarkers(noisy), 5);  // The same gaps: same seed, same draws.
  GapFillingOptions options;
  options.rigid_fill = false;
  const GapFillingSummary summary = FillGaps(noisy, options);
  FillGaps(clean, options);
  EXPECT_EQ(summary.total.samples_left, 0);
  EXPECT_EQ(summary.total.gaps_filled_spline, summary.total.gaps_found);
  double previous_clean = 0;
  for (int length : lengths) {
    const auto& samples = removed.at(length);
    const double clean_rms = RmsError(clean, walk.truth, samples);
    const double noisy_rms = RmsError(noisy, walk.truth, samples);
    double gain = 0;
    for (int k = 0; k < length; ++k) gain += SplineNoiseGain(length, k) / length;
    const double predicted = std::sqrt(clean_rms * clean_rms + 3 * kNoiseM * kNoiseM * gain);
    std::printf("spline gap %2d frames: RMS %.3f mm (noise-free %.3f mm, predicted %.3f mm)\n", length,
                noisy_rms * 1e3, clean_rms * 1e3, predicted * 1e3);
    constexpr double kPredictionTol = 0.15;
    EXPECT_NEAR(noisy_rms / predicted, 1, kPredictionTol) << length << " frames";
    EXPECT_GT(clean_rms, previous_clean) << length << " frames";
    previous_clean = clean_rms;
  }
  // A 10-frame gap stays within a centimetre RMS. The simulated walk is not smooth everywhere: at each heel
  // strike the whole body dips about 15 mm within 2-3 frames (third differences of 15 mm a frame, against
  // < 1 mm elsewhere), which no spline across a gap can see; a 10-frame gap spans one in about a sixth of
  // the cases (10 of a 65-frame step) and misses up to the whole dip there: RMS ~ 15 mm / sqrt(6) = 6 mm.
  constexpr double kMaxRmsTenFramesM = 10e-3;
  EXPECT_LT(RmsError(noisy, walk.truth, removed.at(10)), kMaxRmsTenFramesM);
}

// Rigid fill: markers of the segments with four markers (head, thorax, pelvis) placed from the other three,
// for gaps far beyond the spline's reach. The subject is rigid (no soft tissue): noise-free, the placement is
// exact to rounding whatever the gap. With noise, the error is the noise carried through the fit, per axis
// (n = 3 points at radius r from their centroid, the placed marker at distance d): its own reference sample
// (sigma^2), the translation of the transform from both frames (2 sigma^2 / n) and its rotation levered by
// d (2 sigma^2 / n (d / r)^2, d / r up to ~2.5 on these segments: a marker on the far side of the others);
// per axis up to sqrt(1 + 0.67 + 4.2) = 2.4 sigma, 3-D 4.2 sigma, whatever the gap length (the blend of
// two references only averages their reference-side part). Measured 2.9-3.8 sigma. Bound: 5 sigma.
TEST(FillTruth, RigidFillErrorIsTheNoiseWhateverTheGapLength) {
  const Walk& walk = TheWalk();
  const std::vector<RigidMarkerGroup> groups = RigidGroupsFromModel(walk.model);
  std::vector<std::vector<int>> segments;
  for (const RigidMarkerGroup& g : groups) {
    if (g.marker_names.size() < 4) continue;
    segments.emplace_back();
    for (const std::string& name : g.marker_names) segments.back().push_back(*walk.truth.IndexOf(name));
  }
  ASSERT_EQ(segments.size(), 3u);  // Head, thorax, pelvis.
  constexpr double kMaxRmsM = 5 * kNoiseM;
  constexpr double kNoiseFreeM = 1e-9;
  GapFillingOptions options;
  options.rigid_groups = groups;
  for (int length : {5, 20, 60, 120, 240}) {
    // One marker of each segment at a time, so that the other three stay present.
    double sum = 0;
    int n = 0, left = 0;
    for (int round = 0; round < 4; ++round) {
      MarkerTrajectories noisy = WithNoise(walk.truth, kNoiseM, 13 + round);
      std::vector<std::pair<int, int>> removed;
      std::mt19937_64 rng(length * 4 + round);
      for (const std::vector<int>& segment : segments) {
        std::uniform_int_distribution<int> start(1, noisy.NumFrames() - length - 1);
        const int first = start(rng);
        for (int f = first; f < first + length; ++f) {
          noisy.SetMissing(f, segment[round]);
          removed.emplace_back(f, segment[round]);
        }
      }
      MarkerTrajectories clean = walk.truth;
      for (auto [f, m] : removed) clean.SetMissing(f, m);
      FillGaps(clean, options);
      for (auto [f, m] : removed) {
        ASSERT_LT((clean.At(f, m)->position_in_world - walk.truth.At(f, m)->position_in_world).norm(),
                  kNoiseFreeM)
            << "frame " << f << " marker " << m;
      }
      const GapFillingSummary summary = FillGaps(noisy, options);
      left += summary.total.samples_left;
      EXPECT_EQ(summary.total.samples_filled_rigid, 3 * length);
      const double rms = RmsError(noisy, walk.truth, removed);
      sum += rms * rms * removed.size();
      n += static_cast<int>(removed.size());
    }
    const double rms = std::sqrt(sum / n);
    std::printf("rigid gap %3d frames: RMS %.3f mm over %d samples\n", length, rms * 1e3, n);
    EXPECT_EQ(left, 0) << length;
    EXPECT_LT(rms, kMaxRmsM) << length << " frames";
  }
}

// Filled flags sit exactly on the removed samples, present samples are untouched, and nothing appears at
// the take's ends (every marker cut there: no segment has references left to place from).
TEST(FillTruth, FlagsExactlyOnRemovedSamplesAndNothingExtrapolated) {
  const Walk& walk = TheWalk();
  MarkerTrajectories noisy = WithNoise(walk.truth, kNoiseM, 17);
  const Removed removed = CutGaps(noisy, {1, 2, 4, 7, 10, 30, 90}, AllMarkers(noisy), 19);
  constexpr int kEnd = 5;
  for (int m = 0; m < noisy.NumMarkers(); ++m) {
    for (int k = 0; k < kEnd; ++k) {
      noisy.SetMissing(k, m);
      noisy.SetMissing(noisy.NumFrames() - 1 - k, m);
    }
  }
  std::set<std::pair<int, int>> cut;
  for (const auto& [length, samples] : removed) cut.insert(samples.begin(), samples.end());
  const MarkerTrajectories before = noisy;
  GapFillingOptions options;
  options.rigid_groups = RigidGroupsFromModel(walk.model);
  const GapFillingSummary summary = FillGaps(noisy, options);
  int present = 0, filled = 0;
  for (int f = 0; f < noisy.NumFrames(); ++f) {
    const bool at_end = f < kEnd || f >= noisy.NumFrames() - kEnd;
    for (int m = 0; m < noisy.NumMarkers(); ++m) {
      const auto& s = noisy.At(f, m);
      present += s.has_value();
      if (at_end) {
        EXPECT_FALSE(s.has_value()) << "frame " << f << " marker " << m;
      } else if (before.At(f, m)) {
        ASSERT_TRUE(s.has_value());
        EXPECT_FALSE(s->filled);
        EXPECT_EQ(s->position_in_world, before.At(f, m)->position_in_world);
      } else if (s) {
        EXPECT_TRUE(s->filled);
        EXPECT_TRUE(cut.count({f, m})) << "frame " << f << " marker " << m;
        ++filled;
      }
    }
  }
  EXPECT_EQ(filled, summary.total.samples_filled_rigid + summary.total.samples_filled_spline);
  EXPECT_EQ(summary.total.gaps_left_at_ends, 2 * noisy.NumMarkers());
  // Everything up to 10 frames is closed, and every gap of the 12 markers of 4-marker segments; the 30- and
  // 90-frame gaps of the other markers stay open unless a segment placed part of them.
  std::printf(
      "after filling: %d of %d marker-frames present (%d missing before); %d gaps: %d rigid, %d "
      "spline, %d mixed, %d too long, %d at ends\n",
      present, noisy.NumFrames() * noisy.NumMarkers(), before.NumMissing(), summary.total.gaps_found,
      summary.total.gaps_filled_rigid, summary.total.gaps_filled_spline, summary.total.gaps_filled_mixed,
      summary.total.gaps_left_too_long, summary.total.gaps_left_at_ends);
  for (const MarkerGapFigures& m : summary.markers) EXPECT_LE(m.gaps_left_too_long, 2) << m.marker;
}

// Filtering the noisy walk: the RMS error against truth is the filter's distortion of the walk itself
// (measured by filtering the noise-free truth) and the noise the bandwidth lets through (sigma x the RMS
// gain over the Nyquist band, 0.32 for 6 Hz at 120 Hz), in quadrature; before filtering it is sqrt(3)
// sigma.
TEST(FillTruth, FilteringReducesNoiseAsTheBandwidthPredicts) {
  const Walk& walk = TheWalk();
  MarkerTrajectories clean = walk.truth, noisy = WithNoise(walk.truth, kNoiseM, 23);
  const ButterworthFilterOptions options;  // 6 Hz, order 2.
  FilterTrajectories(noisy, options);
  FilterTrajectories(clean, options);
  std::vector<std::pair<int, int>> all;
  for (int f = 0; f < noisy.NumFrames(); ++f) {
    for (int m = 0; m < noisy.NumMarkers(); ++m) all.emplace_back(f, m);
  }
  const double distortion = RmsError(clean, walk.truth, all);
  const double filtered = RmsError(noisy, walk.truth, all);
  constexpr int kSteps = 10000;
  double power = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double g =
        ButterworthGain(options, noisy.FrameRateHz(), (i + 0.5) / kSteps * noisy.FrameRateHz() / 2);
    power += g * g / kSteps;
  }
  const double noise_left = std::sqrt(3 * power) * kNoiseM;
  const double predicted = std::sqrt(distortion * distortion + noise_left * noise_left);
  std::printf(
      "filter: RMS %.3f mm before, %.3f mm after (noise %.3f mm + distortion %.3f mm predicted %.3f "
      "mm)\n",
      std::sqrt(3.0) * kNoiseM * 1e3, filtered * 1e3, noise_left * 1e3, distortion * 1e3, predicted * 1e3);
  // 40 markers x 650 frames x 3 axes x 0.1 bandwidth ~ 8000 independent noise samples: the RMS estimate
  // scatters by 1%; the distortion's cross term with the noise averages out likewise. 5%.
  constexpr double kPredictionTol = 0.05;
  EXPECT_NEAR(filtered / predicted, 1, kPredictionTol);
}

}  // namespace
}  // namespace mocap
