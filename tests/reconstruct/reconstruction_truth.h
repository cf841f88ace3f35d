// tests/reconstruct/reconstruction_truth.h — a reconstruction scored against the simulator's truth: which
// true marker each output sample is (the majority of its blobs' truth), its 3-D error, ghosts, identity swaps
// within a track, and the share of true marker-frames recovered; and the correspondence blob by blob against
// the simulator's per-blob truth (SimulatedCapture::observed.blobs, truth/blobs.csv).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

#include <Eigen/LU>

#include "reconstruct/reconstruction.h"
#include "sim/session.h"

namespace mocap::testing {

struct ReconstructionScore {
  long long samples = 0, ghost_samples = 0, swaps = 0;
  double rms_error_m = 0, max_error_m = 0;
  // What the camera geometry predicts for that RMS: the Cramer-Rao bound of each sample's cameras at the true
  // position for independent pixel noise noise_px per axis.
  double predicted_rms_error_m = 0;
  long long truth_marker_frames = 0, recovered_marker_frames = 0;  // Truth markers seen by >= 2 cameras.
  double RecoveredFraction() const {
    return truth_marker_frames ? double(recovered_marker_frames) / truth_marker_frames : 0;
  }
  double GhostFraction() const { return samples ? double(ghost_samples) / samples : 0; }
};

// Votes of the truth points per output sample (frame, track): the blobs its point used or claimed, each
// voting for its single marker, -1 for a ghost, a reflection or a merged blob.
using SampleVotes = std::map<std::pair<int, int>, std::map<int, int>>;

inline SampleVotes VotesOfSamples(const Reconstruction& r, const sim::SimulatedCapture& capture) {
  const Take& take = capture.observed.take;
  SampleVotes votes;
  for (std::size_t i = 0; i < take.observations.size(); ++i) {
    const sim::BlobTruth& b = capture.observed.blobs[i];
    const bool single = b.kind == sim::BlobKind::kMarker && b.points.size() == 1;
    const int track = r.track_of_observation[i];
    if (track >= 0) ++votes[{take.observations.FrameOf(i), track}][single ? b.points[0] : -1];
  }
  return votes;
}

// The truth point a sample is: the strict majority of its votes; -1 (a ghost sample) without one.
inline int TruthPointOfSample(const std::map<int, int>& votes) {
  int best = -1, best_votes = 0, total = 0;
  for (const auto& [point, n] : votes) {
    total += n;
    if (n > best_votes) best = point, best_votes = n;
  }
  return best >= 0 && 2 * best_votes > total ? best : -1;
}

inline ReconstructionScore ScoreReconstruction(const Reconstruction& r, const sim::SimulatedCapture& capture,
                                               const CameraRig& rig, double noise_px) {
  const Take& take = capture.observed.take;
  const int num_points = capture.markers.NumMarkers();
  // Per (frame, point): cameras that saw it alone in a blob.
  std::map<std::pair<int, int>, int> views_of_point;
  for (std::size_t i = 0; i < take.observations.size(); ++i) {
    const sim::BlobTruth& b = capture.observed.blobs[i];
    if (b.kind == sim::BlobKind::kMarker && b.points.size() == 1)
      ++views_of_point[{take.observations.FrameOf(i), b.points[0]}];
  }
  const SampleVotes votes = VotesOfSamples(r, capture);
  ReconstructionScore score;
  double sum_sq = 0, predicted_sum_sq = 0;
  std::map<int, int> identity;  // Track -> truth point of its latest sample.
  std::vector<std::vector<bool>> recovered(take.num_frames, std::vector<bool>(num_points, false));
  for (const auto& [key, v] : votes) {
    const auto [frame, track] = key;
    const int best = TruthPointOfSample(v);
    ++score.samples;
    if (best < 0) {
      ++score.ghost_samples;
      continue;
    }
    const auto& truth = capture.markers.At(frame, best);
    const auto& got = r.trajectories.At(frame, track);
    if (!truth || !got) continue;
    const double e = (got->position_in_world - truth->position_in_world).norm();
    sum_sq += e * e;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    for (int c : got->cameras->Indices()) {
      Eigen::Matrix<double, 2, 3> jacobian;
      constexpr double kStepM = 1e-6;
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(a) * kStepM;
        jacobian.col(a) = (*rig.cameras[c].Project(truth->position_in_world + d) -
                           *rig.cameras[c].Project(truth->position_in_world - d)) /
                          (2 * kStepM);
      }
      information += jacobian.transpose() * jacobian / (noise_px * noise_px);
    }
    predicted_sum_sq += information.inverse().trace();
    score.max_error_m = std::max(score.max_error_m, e);
    recovered[frame][best] = true;
    const auto it = identity.find(track);
    if (it != identity.end() && it->second != best) ++score.swaps;
    identity[track] = best;
  }
  const long long good = score.samples - score.ghost_samples;
  score.rms_error_m = good ? std::sqrt(sum_sq / good) : 0;
  score.predicted_rms_error_m = good ? std::sqrt(predicted_sum_sq / good) : 0;
  for (const auto& [key, n] : views_of_point) {
    if (n < 2) continue;
    ++score.truth_marker_frames;
    if (recovered[key.first][key.second]) ++score.recovered_marker_frames;
  }
  return score;
}

// The correspondence blob by blob: each share is of the blobs of that kind in the take.
struct CorrespondenceScore {
  long long marker_blobs = 0,
            own_marker = 0;      // Single-marker blobs; in the solve of their own marker's point.
  long long marker_flagged = 0;  // Single-marker blobs flagged merged (wrongly).
  long long ghost_blobs = 0, ghosts_rejected = 0;  // Rejected: claimed by no point.
  long long reflection_blobs = 0, reflections_rejected = 0;
  long long merged_blobs = 0, merged_flagged = 0;
  long long merged_in_solve = 0;  // Merged blobs in a point's solve, flagged (kMergedUsed) or not.
  static double Share(long long n, long long of) { return of ? double(n) / of : 0; }
  double OwnMarkerShare() const { return Share(own_marker, marker_blobs); }
  double MarkerFlaggedShare() const { return Share(marker_flagged, marker_blobs); }
  double GhostsRejectedShare() const { return Share(ghosts_rejected, ghost_blobs); }
  double ReflectionsRejectedShare() const { return Share(reflections_rejected, reflection_blobs); }
  double MergedFlaggedShare() const { return Share(merged_flagged, merged_blobs); }
  double MergedInSolveShare() const { return Share(merged_in_solve, merged_blobs); }
};

inline CorrespondenceScore ScoreCorrespondence(const Reconstruction& r,
                                               const sim::SimulatedCapture& capture) {
  const Take& take = capture.observed.take;
  const SampleVotes votes = VotesOfSamples(r, capture);
  CorrespondenceScore score;
  for (std::size_t i = 0; i < take.observations.size(); ++i) {
    const sim::BlobTruth& b = capture.observed.blobs[i];
    const ObservationUse use = r.use_of_observation[i];
    const bool claimed = r.track_of_observation[i] >= 0;
    const bool flagged = use == ObservationUse::kMergedLeftOut || use == ObservationUse::kMergedUsed;
    switch (b.kind) {
      case sim::BlobKind::kMarker: {
        ++score.marker_blobs;
        if (flagged) ++score.marker_flagged;
        if (use != ObservationUse::kUsed) break;
        const auto it = votes.find({take.observations.FrameOf(i), r.track_of_observation[i]});
        if (it != votes.end() && TruthPointOfSample(it->second) == b.points[0]) ++score.own_marker;
        break;
      }
      case sim::BlobKind::kGhost:
        ++score.ghost_blobs;
        if (!claimed) ++score.ghosts_rejected;
        break;
      case sim::BlobKind::kReflection:
        ++score.reflection_blobs;
        if (!claimed) ++score.reflections_rejected;
        break;
      case sim::BlobKind::kMerged:
        ++score.merged_blobs;
        if (flagged) ++score.merged_flagged;
        if (use == ObservationUse::kUsed || use == ObservationUse::kMergedUsed) ++score.merged_in_solve;
        break;
    }
  }
  return score;
}

}  // namespace mocap::testing
