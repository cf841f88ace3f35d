#include "reconstruct/trajectory_filter.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace mocap {
namespace {

constexpr double kFilterRateHz = 120;

ButterworthFilterOptions SixHz() {
  ButterworthFilterOptions options;
  options.cutoff_hz = 6;
  options.order = 2;
  return options;
}

std::vector<double> Sinusoid(double frequency_hz, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(2 * std::numbers::pi * frequency_hz * i / kFilterRateHz + 0.3);
  return x;
}

// Amplitude and phase (rad) of the frequency_hz component of x[first, last), by least squares on sin and cos
// over whole periods.
std::pair<double, double> Component(const std::vector<double>& x, double frequency_hz, int first, int last) {
  Eigen::MatrixXd a(last - first, 2);
  Eigen::VectorXd b(last - first);
  for (int i = first; i < last; ++i) {
    const double phase = 2 * std::numbers::pi * frequency_hz * i / kFilterRateHz + 0.3;
    a(i - first, 0) = std::sin(phase);
    a(i - first, 1) = std::cos(phase);
    b(i - first) = x[i];
  }
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(b);
  return {c.norm(), std::atan2(c(1), c(0))};
}

// Steady-state gain in the middle of a 20 s signal (edges 2 s away: the padding's transient has decayed).
std::pair<double, double> MeasuredGain(const ButterworthFilterOptions& options, double frequency_hz) {
  constexpr int kFrames = 2400, kEdge = 240;
  std::vector<double> x = Sinusoid(frequency_hz, kFrames);
  FiltFilt(options, kFilterRateHz, x);
  return Component(x, frequency_hz, kEdge, kFrames - kEdge);
}

// A sinusoid at a third of the cutoff passes with gain within 1% of 1 (the response predicts 0.9949 for
// order 2: 1 / (1 + (f / f_pass)^4) with the warped ratio 0.27) and no phase shift.
TEST(TrajectoryFilter, PassbandSinusoidPassesWithinOnePercent) {
  constexpr double kPassbandTolerance = 0.01;
  constexpr double kPhaseTolRad = 1e-9;  // Zero phase, to rounding over 2000 samples.
  const auto [gain, phase] = MeasuredGain(SixHz(), 2);
  EXPECT_NEAR(gain, 1, kPassbandTolerance);
  EXPECT_NEAR(gain, ButterworthGain(SixHz(), kFilterRateHz, 2), 1e-6);
  EXPECT_NEAR(phase, 0, kPhaseTolRad);
}

// At the cutoff the forward-backward result is -3 dB (Winter's correction), and well above it the
// attenuation is what the doubled order predicts: 4x the cutoff -> 5.4e-3 for order 2, 1.2e-5 for order 4.
TEST(TrajectoryFilter, AttenuationFollowsTheCorrectedResponse) {
  constexpr double kGainTol = 1e-6;  // Steady state in the middle of the run: the response is exact.
  EXPECT_NEAR(MeasuredGain(SixHz(), 6).first, 1 / std::sqrt(2.0), kGainTol);
  EXPECT_NEAR(ButterworthGain(SixHz(), kFilterRateHz, 6), 1 / std::sqrt(2.0), 1e-12);
  for (int order : {1, 2, 3, 4}) {
    ButterworthFilterOptions options = SixHz();
    options.order = order;
    const double predicted = ButterworthGain(options, kFilterRateHz, 24);
    EXPECT_NEAR(MeasuredGain(options, 24).first, predicted, kGainTol) << "order " << order;
    EXPECT_NEAR(MeasuredGain(options, 6).first, 1 / std::sqrt(2.0), kGainTol) << "order " << order;
  }
  // Order 2 at 24 Hz: 1 / (1 + (0.802 tan(pi / 5) / tan(pi / 20))^4) = 1 / (1 + 3.68^4).
  EXPECT_NEAR(
      ButterworthGain(SixHz(), kFilterRateHz, 24),
      1 / (1 + std::pow(0.8022 * std::tan(std::numbers::pi / 5) / std::tan(std::numbers::pi / 20), 4)), 1e-5);
}

// Zero lag: a step in the middle of a run is filtered into an antisymmetric transition about the step
// (y[c + k] - 1/2 = 1/2 - y[c - 1 - k]), with the overshoot of the filter but no delay.
TEST(TrajectoryFilter, StepResponseIsSymmetric) {
  constexpr int kFrames = 1000, kStep = 500;
  constexpr double kSymmetryTol = 1e-9;  // The ringing from the far ends has decayed below this.
  std::vector<double> x(kFrames, 0);
  for (int i = kStep; i < kFrames; ++i) x[i] = 1;
  FiltFilt(SixHz(), kFilterRateHz, x);
  for (int k = 0; k < 200; ++k) {
    EXPECT_NEAR(x[kStep + k] - 0.5, 0.5 - x[kStep - 1 - k], kSymmetryTol) << "k " << k;
  }
  EXPECT_GT(x[kStep], 0.5);
  EXPECT_LT(x[kStep - 1], 0.5);
  // Flat ends stay exactly flat: the reflection and the steady-state start add no edge transient.
  EXPECT_NEAR(x.front(), 0, 1e-12);
  EXPECT_NEAR(x.back(), 1, 1e-12);
}

// White noise of standard deviation sigma leaves the filter with sigma * sqrt(mean of |H|^2 over [0, fs/2]):
// its equivalent noise bandwidth over the Nyquist band: for order 2, the integral of 1 / (1 + (f/f_pass)^4)^2
// is 3 pi / (8 sqrt 2) f_pass = 0.83 x 7.5 Hz = 6.2 Hz of the 60 Hz band, a power ratio of 0.10.
TEST(TrajectoryFilter, NoiseFallsByTheBandwidthRatio) {
  constexpr int kFrames = 24000;
  constexpr double kSigmaM = 0.5e-3;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, kSigmaM);
  std::vector<double> x(kFrames);
  for (double& v : x) v = noise(rng);
  FiltFilt(SixHz(), kFilterRateHz, x);
  double sum = 0;
  for (double v : x) sum += v * v;
  const double rms_ratio = std::sqrt(sum / kFrames) / kSigmaM;
  constexpr int kSteps = 100000;
  double power = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double g = ButterworthGain(SixHz(), kFilterRateHz, (i + 0.5) / kSteps * kFilterRateHz / 2);
    power += g * g / kSteps;
  }
  const double predicted = std::sqrt(power);
  // The filtered noise has about kFrames x power ~ 2500 independent samples: the RMS estimate scatters by
  // 1 / sqrt(2 x 2500) = 1.4%; 5% is over 3 sigma.
  constexpr double kRelativeTol = 0.05;
  EXPECT_NEAR(rms_ratio / predicted, 1, kRelativeTol);
  EXPECT_NEAR(predicted, 0.32, 0.01);  // sqrt(0.10): the noise falls about 3-fold.
}

// Gaps stay gaps: each run is filtered alone, missing samples stay missing, flags are kept.
TEST(TrajectoryFilter, RunsAreFilteredApartAndGapsStay) {
  MarkerTrajectories t({"A", "B"}, 300, kFilterRateHz);
  for (int f = 0; f < 300; ++f) {
    if (f >= 100 && f < 110) continue;
    MarkerSample s;
    s.position_in_world = {std::sin(0.05 * f), f < 100 ? 0.0 : 1.0, 0.01 * f};
    s.filled = f == 50;
    t.Set(f, 0, s);
  }
  t.Set(7, 1, MarkerSample{{1, 2, 3}, 0.001, CameraSet{2}});
  MarkerTrajectories first_run({"A"}, 100, kFilterRateHz);
  for (int f = 0; f < 100; ++f) first_run.Set(f, 0, *t.At(f, 0));
  const TrajectoryFilterSummary summary = FilterTrajectories(t, SixHz());
  FilterTrajectories(first_run, SixHz());
  EXPECT_EQ(summary.runs_filtered, 2);
  EXPECT_EQ(summary.runs_too_short, 1);  // B's single sample.
  EXPECT_EQ(summary.samples_filtered, 290);
  for (int f = 100; f < 110; ++f) EXPECT_FALSE(t.At(f, 0).has_value());
  for (int f = 0; f < 100; ++f) {
    EXPECT_EQ(t.At(f, 0)->position_in_world, first_run.At(f, 0)->position_in_world) << "frame " << f;
    EXPECT_EQ(t.At(f, 0)->filled, f == 50);
  }
  // The step in y between the runs does not leak: each run's constant y stays exactly constant.
  EXPECT_NEAR(t.At(99, 0)->position_in_world.y(), 0, 1e-12);
  EXPECT_NEAR(t.At(110, 0)->position_in_world.y(), 1, 1e-12);
  EXPECT_EQ(t.At(7, 1)->position_in_world, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.At(7, 1)->residual_m, 0.001);
}

TEST(TrajectoryFilter, RejectsBadOptionsAndCutoffsAboveNyquist) {
  MarkerTrajectories t({"A"}, 10, kFilterRateHz);
  ButterworthFilterOptions options = SixHz();
  options.cutoff_hz = 60;  // The Nyquist frequency at 120 Hz.
  EXPECT_THROW(FilterTrajectories(t, options), std::invalid_argument);
  options = SixHz();
  options.order = 0;
  EXPECT_THROW(FilterTrajectories(t, options), std::invalid_argument);
  options = SixHz();
  options.cutoff_hz = std::nan("");
  EXPECT_THROW(FilterTrajectories(t, options), std::invalid_argument);
  MarkerTrajectories no_rate({"A"}, 10, 0);
  EXPECT_THROW(FilterTrajectories(no_rate, SixHz()), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
