// tests/reconstruct/labelling_truth.h — labelled marker trajectories scored against the simulator's truth:
// names are right where the sample lies near the true marker of that name.
#pragma once

#include <cstdio>

#include "core/marker_trajectories.h"

namespace mocap::testing {

struct LabellingScore {
  long long truth_marker_frames = 0;  // Frames x markers of the truth.
  long long correct = 0;              // Truth marker-frames with a sample of that name near the truth.
  long long samples = 0, wrong = 0;   // Output samples, and those far from their name's truth.
  long long filled_samples = 0;
  double rms_measured_error_m = 0;  // Of the correctly named measured (not filled) samples.
  double CorrectFraction() const { return truth_marker_frames ? double(correct) / truth_marker_frames : 0; }
  double WrongFraction() const { return samples ? double(wrong) / samples : 0; }
};

// A sample is its name's marker when it lies within near_m of that marker's true position: measured samples
// are within a millimetre or two, filled ones within a centimetre over the gaps the fill allows, while the
// nearest other marker of the set is more than 3 cm away.
inline LabellingScore ScoreLabelling(const MarkerTrajectories& output, const MarkerTrajectories& truth,
                                     double near_m = 0.02) {
  LabellingScore score;
  double sum_sq = 0;
  long long measured = 0;
  for (int m = 0; m < truth.NumMarkers(); ++m) {
    const std::optional<int> o = output.IndexOf(truth.MarkerNames()[m]);
    for (int f = 0; f < truth.NumFrames(); ++f) {
      const auto& t = truth.At(f, m);
      if (!t) continue;
      ++score.truth_marker_frames;
      if (!o) continue;
      const auto& s = output.At(f, *o);
      if (!s) continue;
      const double e = (s->position_in_world - t->position_in_world).norm();
      if (e < near_m) {
        ++score.correct;
        if (!s->filled) sum_sq += e * e, ++measured;
      }
    }
  }
  for (int m = 0; m < output.NumMarkers(); ++m) {
    const std::optional<int> t = truth.IndexOf(output.MarkerNames()[m]);
    for (int f = 0; f < output.NumFrames(); ++f) {
      const auto& s = output.At(f, m);
      if (!s) continue;
      ++score.samples;
      score.filled_samples += s->filled;
      if (!t || !truth.At(f, *t) ||
          (s->position_in_world - truth.At(f, *t)->position_in_world).norm() >= near_m)
        ++score.wrong;
    }
  }
  score.rms_measured_error_m = measured ? std::sqrt(sum_sq / measured) : 0;
  return score;
}

}  // namespace mocap::testing
