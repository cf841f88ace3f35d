// reconstruct/trajectory_filter.h — zero-lag Butterworth low-pass filtering of 3-D marker trajectories.
//
// Method: a digital Butterworth low-pass of `order` (bilinear transform with the cutoff pre-warped, as
// second-order sections plus one first-order section for an odd order) run forward and then backward over
// each contiguous run of present samples of each marker, per axis (filtfilt). Gaps stay gaps: a run never
// borrows samples across a gap, and no missing sample is created or removed.
//
// Cutoff correction: two passes square the magnitude response, so the effective order doubles and, left
// alone, the -3 dB point would move below the asked cutoff. Each pass is therefore designed for a higher
// cutoff, by C = (2^(1/2) - 1)^(1/(2 order)) (D. A. Winter, "Biomechanics and Motor Control of Human
// Movement", 4th ed. 2009, section 3.4.4.3, for two passes; C = 0.802 for order 2). Winter divides the
// cutoff in Hz by C before pre-warping; here C divides the pre-warped frequency, tan(pi f_pass / fs) =
// tan(pi cutoff_hz / fs) / C, so that the forward-backward result is -3 dB (gain 1/sqrt(2)) exactly at
// cutoff_hz in the digital domain (Winter's form is off by 0.5% in gain at 6 Hz / 120 Hz).
// Magnitude response of the whole (both passes), f in Hz below the Nyquist frequency fs/2:
//   |H(f)| = 1 / (1 + (C tan(pi f / fs) / tan(pi cutoff_hz / fs))^(2 order)).
// ButterworthGain returns it; it has zero phase.
//
// Edges: each run is extended at both ends by odd reflection about its end sample (x[-k] = 2 x[0] - x[k]),
// of min(run length - 1, pad) samples with pad = ceil(2 fs / cutoff_hz) (two periods of the cutoff, 40
// frames for 6 Hz at 120 Hz: PaddingFrames), and each pass starts in the steady state of its first input
// sample (as SciPy's filtfilt with padtype "odd"). A run that starts or ends at rest is thus filtered with
// no edge transient at all; in uniform motion the reflection continues the line and the start transient
// decays within the padding.
#pragma once

#include <string>

#include "core/marker_trajectories.h"
#include "core/summary.h"

namespace mocap {

struct ButterworthFilterOptions {
  double cutoff_hz = 6;  // -3 dB point of the zero-lag result; 6 Hz is Winter's common choice for walking.
  int order = 2;         // Of each pass (the result has twice this order); 1 to 8.
  // Runs shorter than this are left as they are and counted (at least 2: the reflection needs two samples).
  int min_run_frames = 3;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct TrajectoryFilterSummary : StageSummary {
  double frame_rate_hz = 0;
  double pass_cutoff_hz = 0;  // The corrected cutoff of each pass.
  int runs_filtered = 0;
  int runs_too_short = 0;  // Left unfiltered (min_run_frames).
  int samples_filtered = 0;
  std::string BriefReport() const;
};

// |H(f)| of the forward-backward filter at frequency_hz (formula above), for a frame rate frame_rate_hz.
double ButterworthGain(const ButterworthFilterOptions& options, double frame_rate_hz, double frequency_hz);

// The reflection padding (frames) used at each end of a run long enough to allow it.
int PaddingFrames(const ButterworthFilterOptions& options, double frame_rate_hz);

// Filters one contiguous run in place (a signal of one axis), as FilterTrajectories does.
void FiltFilt(const ButterworthFilterOptions& options, double frame_rate_hz, std::vector<double>& signal);

// Filters every marker's present samples in place; their other fields (residual, cameras, filled) are kept.
// Throws std::invalid_argument when options fail Check() or when cutoff_hz is not below the Nyquist
// frequency of the trajectories' frame rate (or the frame rate is not positive).
TrajectoryFilterSummary FilterTrajectories(MarkerTrajectories& trajectories,
                                           const ButterworthFilterOptions& options);

}  // namespace mocap
