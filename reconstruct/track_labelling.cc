// reconstruct/track_labelling.cc — naming tracks at birth from the fitted pose (see the header).
#include "reconstruct/track_labelling.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/configuration.h"
#include "core/stopwatch.h"
#include "reconstruct/model_pose_fit.h"
#include "reconstruct/optimal_assignment.h"

namespace mocap {

namespace {

struct Span {
  int first = -1, last = -1;  // Frames of the first and last sample; first < 0 when the track is empty.
  bool Overlaps(const Span& o) const {
    return first >= 0 && o.first >= 0 && first <= o.last && o.first <= last;
  }
};

}  // namespace

void TrackLabellingOptions::Check() const {
  if (!(max_marker_distance_m > 0) || !std::isfinite(max_marker_distance_m))
    throw std::invalid_argument("TrackLabellingOptions.max_marker_distance_m must be positive");
  if (!(max_named_distance_m > max_marker_distance_m))
    throw std::invalid_argument(
        "TrackLabellingOptions.max_named_distance_m must exceed max_marker_distance_m");
  if (min_named_for_pose < 3)
    throw std::invalid_argument("TrackLabellingOptions.min_named_for_pose must be >= 3");
  if (retry_interval_frames < 1)
    throw std::invalid_argument("TrackLabellingOptions.retry_interval_frames must be >= 1");
  if (!(min_point_share >= 0 && min_point_share <= 1))
    throw std::invalid_argument("TrackLabellingOptions.min_point_share must be in [0, 1]");
  template_fit.Check();
  pose.Check();
}

TrackLabelling LabelTracks(const MarkerTrajectories& tracks, const KinematicModel& subject,
                           const Eigen::VectorXd& start_q, const TrackLabellingOptions& options) {
  options.Check();
  if (start_q.size() != 0 && start_q.size() != subject.nq())
    throw std::invalid_argument("LabelTracks: the start pose has the wrong size");
  const Stopwatch stopwatch;
  const int num_tracks = tracks.NumMarkers(), num_markers = subject.NumMarkers();
  TrackLabelling out;
  TrackLabellingSummary& summary = out.summary;
  summary.num_tracks = num_tracks;
  out.marker_of_track.assign(num_tracks, -1);

  std::vector<Span> span(num_tracks);
  for (int f = 0; f < tracks.NumFrames(); ++f)
    for (int t = 0; t < num_tracks; ++t)
      if (const auto& s = tracks.At(f, t); s && !s->filled) {
        if (span[t].first < 0) span[t].first = f;
        span[t].last = f;
        ++summary.num_samples;
      }
  const double points_per_frame =
      tracks.NumFrames() ? static_cast<double>(summary.num_samples) / tracks.NumFrames() : 0.0;
  if (points_per_frame < options.min_point_share * num_markers) {
    std::ostringstream message;
    message << "the take has " << std::fixed << std::setprecision(1) << points_per_frame
            << " points per frame on average for the subject's " << num_markers
            << " markers: not this marker set";
    summary.termination = Termination::kFailed;
    summary.message = message.str();
    summary.elapsed_s = stopwatch.ElapsedS();
    out.markers = MarkerTrajectories(subject.MarkerNames(), tracks.NumFrames(), tracks.FrameRateHz());
    return out;
  }
  std::vector<std::vector<int>> tracks_of_marker(num_markers);
  auto name_is_free = [&](int marker, int track) {
    for (const int other : tracks_of_marker[marker])
      if (span[other].Overlaps(span[track])) return false;
    return true;
  };

  const double gate_sq = options.max_marker_distance_m * options.max_marker_distance_m;
  const double inf = std::numeric_limits<double>::infinity();
  auto cloud_at = [&](int f, std::vector<int>* present) {
    std::vector<Eigen::Vector3d> cloud;
    for (int t = 0; t < num_tracks; ++t)
      if (const auto& s = tracks.At(f, t); s && !s->filled) {
        cloud.push_back(s->position_in_world);
        if (present) present->push_back(t);
      }
    return cloud;
  };
  TemplateFitOptions template_options = options.template_fit;
  template_options.fit_segment_scales = false;
  const Eigen::VectorXd q_start = start_q.size() ? start_q : Neutral(subject);

  // The seed: of candidate frames where most tracks are present, the one the template fits best.
  int max_present = 0;
  std::vector<int> num_present(tracks.NumFrames(), 0);
  for (int f = 0; f < tracks.NumFrames(); ++f) {
    for (int t = 0; t < num_tracks; ++t)
      if (const auto& s = tracks.At(f, t); s && !s->filled) ++num_present[f];
    max_present = std::max(max_present, num_present[f]);
  }
  std::vector<int> candidates;
  for (int f = 0; f < tracks.NumFrames(); ++f)
    if (max_present > 0 && 10 * num_present[f] >= 9 * max_present) candidates.push_back(f);
  const int num_candidates = std::min<int>(options.num_seed_candidates, candidates.size());
  int seed = -1;
  TemplateFit seed_fit;
  double best_score = inf;
  for (int c = 0; c < num_candidates; ++c) {
    const int f = candidates[(2 * c + 1) * candidates.size() / (2 * num_candidates)];
    const TemplateFit fit = FitTemplateToCloud(subject, cloud_at(f, nullptr), q_start, template_options);
    ++summary.num_template_fits;
    double score = 0;
    for (double d : fit.distance_m) score += std::isnan(d) ? gate_sq : d * d;
    if (score < best_score) best_score = score, seed = f, seed_fit = fit;
  }

  // Name the tracks at frame f to_name from the predicted marker positions.
  auto name_tracks = [&](int f, const std::vector<int>& to_name,
                         const std::vector<Eigen::Vector3d>& predicted,
                         const std::vector<std::optional<Eigen::Vector3d>>& targets,
                         std::vector<int>* next_try, int direction) {
    Eigen::MatrixXd cost(to_name.size(), num_markers);
    for (std::size_t r = 0; r < to_name.size(); ++r) {
      const Eigen::Vector3d& x = tracks.At(f, to_name[r])->position_in_world;
      for (int m = 0; m < num_markers; ++m)
        cost(r, m) = targets[m] || !name_is_free(m, to_name[r]) ? inf : (predicted[m] - x).squaredNorm();
    }
    const std::vector<int> assignment = MinimumCostAssignment(cost, gate_sq);
    for (std::size_t r = 0; r < to_name.size(); ++r) {
      const int t = to_name[r], m = assignment[r];
      if (m < 0) {
        (*next_try)[t] = f + direction * options.retry_interval_frames;
        continue;
      }
      out.marker_of_track[t] = m;
      tracks_of_marker[m].push_back(t);
    }
  };

  // From the seed forward to the end, then from the seed backward to the start.
  double sum_fit_rms = 0;
  for (const int direction : {+1, -1}) {
    if (seed < 0) break;
    Eigen::VectorXd q = seed_fit.q;
    std::vector<int> next_try(num_tracks, direction > 0 ? 0 : tracks.NumFrames());
    // Per track: the first frame of the current run of checks that found it far from its marker.
    constexpr int kNone = std::numeric_limits<int>::min();
    std::vector<int> misfit_since(num_tracks, kNone);
    const int end = direction > 0 ? tracks.NumFrames() : -1;
    for (int f = direction > 0 ? seed : seed - 1; f != end; f += direction) {
      std::vector<int> to_name, present;
      std::vector<std::optional<Eigen::Vector3d>> targets(num_markers);
      int num_named = 0;
      const std::vector<Eigen::Vector3d> cloud = cloud_at(f, &present);
      for (const int t : present) {
        if (out.marker_of_track[t] >= 0) {
          targets[out.marker_of_track[t]] = tracks.At(f, t)->position_in_world;
          ++num_named;
        } else if (direction * (f - next_try[t]) >= 0) {
          to_name.push_back(t);
        }
      }
      const bool check = direction * (f - seed) % options.retry_interval_frames == 0;
      if (to_name.empty() && !check) continue;
      if (f == seed) {
        q = seed_fit.q;
      } else if (num_named >= options.min_named_for_pose) {
        ModelPoseFit fit = FitModelPose(subject, targets, q, {}, options.pose);
        // A named track far from where the fitted pose puts its marker for retry_interval_frames or more
        // carries a wrong name, given at its birth beside another marker (two feet crossing): it loses the
        // name and is named again. (A shorter misfit, such as a few frames merged with a neighbour's blob,
        // does not take the name of a track that is right for the rest of its life.)
        bool renamed = false;
        for (const int t : present) {
          const int m = out.marker_of_track[t];
          if (m < 0) continue;
          if (!(fit.distance_m[m] > options.max_named_distance_m)) {
            misfit_since[t] = kNone;
            continue;
          }
          if (misfit_since[t] == kNone) misfit_since[t] = f;
          if (direction * (f - misfit_since[t]) < options.retry_interval_frames) continue;
          misfit_since[t] = kNone;
          out.marker_of_track[t] = -1;
          std::erase(tracks_of_marker[m], t);
          targets[m].reset();
          to_name.push_back(t);
          ++summary.num_names_withdrawn;
          renamed = true;
        }
        if (renamed) fit = FitModelPose(subject, targets, fit.q, {}, options.pose);
        q = fit.q;
        sum_fit_rms += fit.rms_m;
        ++summary.num_pose_fits;
      } else if (to_name.empty()) {
        continue;
      } else {
        q = FitTemplateToCloud(subject, cloud, q, template_options).q;
        ++summary.num_template_fits;
      }
      if (!to_name.empty())
        name_tracks(f, to_name, ScaledMarkerPositions(subject, q, {}), targets, &next_try, direction);
    }
  }

  // One trajectory per marker from its tracks (their spans do not overlap).
  out.markers = MarkerTrajectories(subject.MarkerNames(), tracks.NumFrames(), tracks.FrameRateHz());
  for (int t = 0; t < num_tracks; ++t) {
    const int m = out.marker_of_track[t];
    if (m < 0) continue;
    ++summary.num_named_tracks;
    for (int f = span[t].first; f >= 0 && f <= span[t].last; ++f)
      if (const auto& s = tracks.At(f, t)) out.markers.Set(f, m, *s);
  }
  for (int t = 0; t < num_tracks; ++t) {
    if (out.marker_of_track[t] >= 0) continue;
    for (int f = span[t].first; f >= 0 && f <= span[t].last; ++f)
      if (const auto& s = tracks.At(f, t); s && !s->filled) ++summary.num_unnamed_samples;
  }
  for (int m = 0; m < num_markers; ++m)
    if (tracks_of_marker[m].empty()) summary.never_named.push_back(subject.marker(m).name);
  summary.mean_fit_rms_m = summary.num_pose_fits ? sum_fit_rms / summary.num_pose_fits : 0;
  summary.termination = summary.num_named_tracks > 0 ? Termination::kConverged : Termination::kFailed;
  if (summary.num_named_tracks == 0) summary.message = "no track could be named";
  if (!summary.never_named.empty()) {
    std::string names;
    for (const std::string& n : summary.never_named) names += (names.empty() ? "" : ", ") + n;
    summary.warnings.push_back("markers never seen: " + names);
  }
  summary.elapsed_s = stopwatch.ElapsedS();
  return out;
}

}  // namespace mocap
