#include "reconstruct/trajectory_filter.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/stopwatch.h"

namespace mocap {

namespace {

// One section in direct form II transposed: y = b0 x + z1; z1 = b1 x - a1 y + z2; z2 = b2 x - a2 y.
// A first-order section has b2 = a2 = 0.
struct Section {
  double b0, b1, b2, a1, a2;
};

// The pre-warped per-pass cutoff tan(pi f_pass / fs): Winter's correction applied to the warped frequency,
// so that the two passes together are -3 dB exactly at cutoff_hz.
double WarpedPassCutoff(const ButterworthFilterOptions& options, double frame_rate_hz) {
  const double c = std::pow(std::sqrt(2.0) - 1, 1.0 / (2 * options.order));
  return std::tan(std::numbers::pi * options.cutoff_hz / frame_rate_hz) / c;
}

double PassCutoffHz(const ButterworthFilterOptions& options, double frame_rate_hz) {
  return frame_rate_hz / std::numbers::pi * std::atan(WarpedPassCutoff(options, frame_rate_hz));
}

std::vector<Section> Design(const ButterworthFilterOptions& options, double frame_rate_hz) {
  const double k = WarpedPassCutoff(options, frame_rate_hz);
  const int n = options.order;
  std::vector<Section> sections;
  for (int i = 0; i < n / 2; ++i) {
    // The analogue pole pair at angle theta from the negative real axis: s^2 + 2 cos(theta) s + 1; the
    // poles sit at pi (2 k + 1 - n) / (2 n), k = 0 .. n - 1 (a real pole at 0 for odd n).
    const double theta = std::numbers::pi * (n - 1 - 2 * i) / (2.0 * n);
    const double two_cos = 2 * std::cos(theta);
    const double norm = 1 / (1 + two_cos * k + k * k);
    const double b0 = k * k * norm;
    sections.push_back({b0, 2 * b0, b0, 2 * (k * k - 1) * norm, (1 - two_cos * k + k * k) * norm});
  }
  if (n % 2 == 1) {
    const double b0 = k / (1 + k);
    sections.push_back({b0, b0, 0, (k - 1) / (k + 1), 0});
  }
  return sections;
}

// One pass over x, each section started in its steady state for the constant input x[0] (unit DC gain:
// z1 = (1 - b0) x0, z2 = (b2 - a2) x0).
void Pass(const std::vector<Section>& sections, std::vector<double>& x) {
  for (const Section& s : sections) {
    const double x0 = x.front();
    double z1 = (1 - s.b0) * x0, z2 = (s.b2 - s.a2) * x0;
    for (double& v : x) {
      const double in = v, out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
}

void FiltFiltRun(const std::vector<Section>& sections, int pad_frames, std::vector<double>& signal,
                 std::vector<double>& padded) {
  const int n = static_cast<int>(signal.size());
  const int pad = std::min(pad_frames, n - 1);
  padded.resize(n + 2 * pad);
  for (int k = 0; k < pad; ++k) {
    padded[pad - 1 - k] = 2 * signal.front() - signal[k + 1];
    padded[pad + n + k] = 2 * signal.back() - signal[n - 2 - k];
  }
  std::copy(signal.begin(), signal.end(), padded.begin() + pad);
  Pass(sections, padded);
  std::reverse(padded.begin(), padded.end());
  Pass(sections, padded);
  std::reverse(padded.begin(), padded.end());
  std::copy(padded.begin() + pad, padded.begin() + pad + n, signal.begin());
}

void CheckRate(const ButterworthFilterOptions& options, double frame_rate_hz) {
  MOCAP_CHECK(std::isfinite(frame_rate_hz) && frame_rate_hz > 0,
              "the frame rate must be positive (is " << frame_rate_hz << " Hz)");
  MOCAP_CHECK(options.cutoff_hz < frame_rate_hz / 2, "cutoff_hz " << options.cutoff_hz
                                                                  << " must be below the Nyquist frequency "
                                                                  << frame_rate_hz / 2 << " Hz");
}

}  // namespace

void ButterworthFilterOptions::Check() const {
  MOCAP_CHECK(std::isfinite(cutoff_hz) && cutoff_hz > 0, "cutoff_hz must be positive");
  MOCAP_CHECK(order >= 1 && order <= 8, "order must be in [1, 8]");
  MOCAP_CHECK(min_run_frames >= 2, "min_run_frames must be >= 2");
}

std::string TrajectoryFilterSummary::BriefReport() const {
  std::ostringstream out;
  out << StageSummary::BriefReport("filter") << "\n  " << runs_filtered << " runs (" << samples_filtered
      << " samples) filtered, " << runs_too_short << " too short, " << pass_cutoff_hz << " Hz per pass";
  return out.str();
}

double ButterworthGain(const ButterworthFilterOptions& options, double frame_rate_hz, double frequency_hz) {
  const double ratio =
      std::tan(std::numbers::pi * frequency_hz / frame_rate_hz) / WarpedPassCutoff(options, frame_rate_hz);
  return 1 / (1 + std::pow(ratio, 2 * options.order));
}

int PaddingFrames(const ButterworthFilterOptions& options, double frame_rate_hz) {
  return static_cast<int>(std::ceil(2 * frame_rate_hz / options.cutoff_hz));
}

void FiltFilt(const ButterworthFilterOptions& options, double frame_rate_hz, std::vector<double>& signal) {
  options.Check();
  CheckRate(options, frame_rate_hz);
  if (static_cast<int>(signal.size()) < options.min_run_frames) return;
  std::vector<double> padded;
  FiltFiltRun(Design(options, frame_rate_hz), PaddingFrames(options, frame_rate_hz), signal, padded);
}

TrajectoryFilterSummary FilterTrajectories(MarkerTrajectories& trajectories,
                                           const ButterworthFilterOptions& options) {
  options.Check();
  const double rate = trajectories.FrameRateHz();
  CheckRate(options, rate);
  const Stopwatch stopwatch;
  TrajectoryFilterSummary summary;
  summary.frame_rate_hz = rate;
  summary.pass_cutoff_hz = PassCutoffHz(options, rate);
  const std::vector<Section> sections = Design(options, rate);
  const int pad = PaddingFrames(options, rate);
  std::vector<double> axes[3], padded;
  for (int m = 0; m < trajectories.NumMarkers(); ++m) {
    for (int first = 0; first < trajectories.NumFrames();) {
      if (!trajectories.At(first, m)) {
        ++first;
        continue;
      }
      int end = first;
      while (end < trajectories.NumFrames() && trajectories.At(end, m)) ++end;
      const int n = end - first;
      if (n < options.min_run_frames) {
        ++summary.runs_too_short;
      } else {
        // One strided pass over the frame-major samples each way; the filter runs on contiguous axes.
        for (auto& a : axes) a.resize(n);
        for (int f = first; f < end; ++f) {
          const Eigen::Vector3d& p = trajectories.At(f, m)->position_in_world;
          for (int k = 0; k < 3; ++k) axes[k][f - first] = p[k];
        }
        for (auto& a : axes) FiltFiltRun(sections, pad, a, padded);
        for (int f = first; f < end; ++f) {
          Eigen::Vector3d& p = trajectories.At(f, m)->position_in_world;
          for (int k = 0; k < 3; ++k) p[k] = axes[k][f - first];
        }
        ++summary.runs_filtered;
        summary.samples_filtered += n;
      }
      first = end;
    }
  }
  summary.termination = Termination::kConverged;
  summary.elapsed_s = stopwatch.ElapsedS();
  return summary;
}

}  // namespace mocap
