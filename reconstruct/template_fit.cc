// reconstruct/template_fit.cc — articulated ICP from several headings (see the header).
#include "reconstruct/template_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "reconstruct/optimal_assignment.h"

namespace mocap {

namespace {

double VerticalExtent(const std::vector<Eigen::Vector3d>& points) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector3d& p : points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  return points.empty() ? 0 : hi - lo;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / std::max<std::size_t>(points.size(), 1);
}

// The root of q turned about the world's vertical through `pivot` by `angle_rad` (rotation and position).
void TurnAboutVertical(const KinematicModel& model, double angle_rad, const Eigen::Vector3d& pivot,
                       Eigen::VectorXd* q) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
  const int iq = model.ConfigurationOffset(0);
  if (model.joint(0).type != JointType::kFree) return;  // A fixed base cannot turn.
  Eigen::Map<Eigen::Vector3d> position(q->data() + iq);
  Eigen::Map<Eigen::Quaterniond> rotation(q->data() + iq + 3);
  position = pivot + turn * (Eigen::Vector3d(position) - pivot);
  rotation = turn * Eigen::Quaterniond(rotation);
}

void MoveRoot(const KinematicModel& model, const Eigen::Vector3d& by, Eigen::VectorXd* q) {
  if (model.joint(0).type != JointType::kFree) return;
  q->segment<3>(model.ConfigurationOffset(0)) += by;
}

// One start's state between rounds.
struct Attempt {
  Eigen::VectorXd q;
  std::vector<double> scale;
  TemplateFit fit;
  double score = std::numeric_limits<double>::infinity();
};

double GateOfRound(const TemplateFitOptions& options, int round) {
  const double t = options.num_rounds > 1 ? double(round) / (options.num_rounds - 1) : 1.0;
  return options.initial_gate_m * std::pow(options.max_marker_distance_m / options.initial_gate_m, t);
}

std::vector<int> Pair(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud,
                      const Attempt& attempt, double gate, Eigen::MatrixXd* cost) {
  const std::vector<Eigen::Vector3d> x = ScaledMarkerPositions(model, attempt.q, attempt.scale);
  cost->resize(model.NumMarkers(), static_cast<Eigen::Index>(cloud.size()));
  for (int i = 0; i < model.NumMarkers(); ++i)
    for (std::size_t p = 0; p < cloud.size(); ++p) (*cost)(i, p) = (x[i] - cloud[p]).squaredNorm();
  return MinimumCostAssignment(*cost, gate * gate);
}

// Rounds [from, to) of step 2, then the pairing and score at the gate of round `to - 1` (the final gate
// after the last round).
void RunRounds(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud, int from, int to,
               const TemplateFitOptions& options, Attempt* attempt) {
  Eigen::MatrixXd cost;
  for (int round = from; round < to; ++round) {
    const double gate = GateOfRound(options, round);
    const std::vector<int> point_of_marker = Pair(model, cloud, *attempt, gate, &cost);
    std::vector<std::optional<Eigen::Vector3d>> targets(model.NumMarkers());
    for (int i = 0; i < model.NumMarkers(); ++i)
      if (point_of_marker[i] >= 0) targets[i] = cloud[point_of_marker[i]];
    ModelPoseFitOptions pose = options.pose;
    pose.fit_segment_scales = options.fit_segment_scales && 2 * round >= options.num_rounds;
    pose.robust_scale_m = std::max(options.pose.robust_scale_m, gate / 2);
    const ModelPoseFit fit = FitModelPose(model, targets, attempt->q, attempt->scale, pose);
    attempt->q = fit.q;
    attempt->scale = fit.segment_scale;
  }
  const double gate = GateOfRound(options, to - 1);
  const std::vector<int> point_of_marker = Pair(model, cloud, *attempt, gate, &cost);
  TemplateFit& fit = attempt->fit;
  fit = TemplateFit{};
  fit.q = attempt->q;
  fit.segment_scale = attempt->scale;
  fit.point_of_marker = point_of_marker;
  fit.distance_m.assign(model.NumMarkers(), std::numeric_limits<double>::quiet_NaN());
  attempt->score = 0;
  double sum_sq = 0;
  int placed = 0;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    if (point_of_marker[i] < 0) {
      attempt->score += gate * gate;
      fit.unplaced.push_back(model.marker(i).name);
      continue;
    }
    const double d_sq = cost(i, point_of_marker[i]);
    fit.distance_m[i] = std::sqrt(d_sq);
    attempt->score += d_sq;
    sum_sq += d_sq;
    ++placed;
  }
  fit.rms_m = placed ? std::sqrt(sum_sq / placed) : 0;
}

}  // namespace

void TemplateFitOptions::Check() const {
  if (num_heading_starts < 1)
    throw std::invalid_argument("TemplateFitOptions.num_heading_starts must be >= 1");
  if (num_rounds < 1) throw std::invalid_argument("TemplateFitOptions.num_rounds must be >= 1");
  if (num_screening_rounds < 1 || num_kept_starts < 1)
    throw std::invalid_argument("TemplateFitOptions: num_screening_rounds and num_kept_starts must be >= 1");
  if (!(max_marker_distance_m > 0) || !(initial_gate_m >= max_marker_distance_m) ||
      !std::isfinite(initial_gate_m))
    throw std::invalid_argument(
        "TemplateFitOptions: need 0 < max_marker_distance_m <= initial_gate_m, both finite");
  pose.Check();
}

TemplateFit FitTemplateToCloud(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud,
                               const Eigen::VectorXd& start_q, const TemplateFitOptions& options) {
  options.Check();
  if (cloud.empty()) throw std::invalid_argument("FitTemplateToCloud: the cloud is empty");
  if (start_q.size() != 0 && start_q.size() != model.nq())
    throw std::invalid_argument("FitTemplateToCloud: the start pose has the wrong size");
  const Eigen::VectorXd q0 = start_q.size() ? start_q : Neutral(model);
  std::vector<double> scale(model.NumJoints(), 1.0);
  if (options.fit_segment_scales) {
    const double template_height = VerticalExtent(ScaledMarkerPositions(model, q0, scale));
    const double cloud_height = VerticalExtent(cloud);
    if (template_height > 0 && cloud_height > 0)
      scale.assign(model.NumJoints(), cloud_height / template_height);
  }
  const Eigen::Vector3d cloud_centroid = Centroid(cloud);
  // Every heading for the screening rounds, the best num_kept_starts for the rest.
  std::vector<Attempt> attempts;
  const int screen = std::min(options.num_screening_rounds, options.num_rounds);
  for (int h = 0; h < options.num_heading_starts; ++h) {
    Attempt attempt{q0, scale, {}, 0};
    const Eigen::Vector3d centroid = Centroid(ScaledMarkerPositions(model, attempt.q, scale));
    TurnAboutVertical(model, 2 * std::numbers::pi * h / options.num_heading_starts, centroid, &attempt.q);
    MoveRoot(model, cloud_centroid - centroid, &attempt.q);
    RunRounds(model, cloud, 0, screen, options, &attempt);
    attempts.push_back(std::move(attempt));
  }
  std::sort(attempts.begin(), attempts.end(),
            [](const Attempt& a, const Attempt& b) { return a.score < b.score; });
  attempts.resize(std::min<std::size_t>(attempts.size(), options.num_kept_starts));
  for (Attempt& attempt : attempts) RunRounds(model, cloud, screen, options.num_rounds, options, &attempt);
  return std::min_element(attempts.begin(), attempts.end(),
                          [](const Attempt& a, const Attempt& b) { return a.score < b.score; })
      ->fit;
}

StaticCloud StaticCloudFromTracks(const MarkerTrajectories& tracks, double merge_distance_m) {
  struct Sum {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::vector<Sum> per_track(tracks.NumMarkers());
  for (int f = 0; f < tracks.NumFrames(); ++f)
    for (int t = 0; t < tracks.NumMarkers(); ++t)
      if (const auto& s = tracks.At(f, t); s && !s->filled)
        per_track[t].sum += s->position_in_world, ++per_track[t].n;
  StaticCloud cloud;
  std::vector<Sum> per_point;
  for (int t = 0; t < tracks.NumMarkers(); ++t) {
    if (per_track[t].n == 0) continue;
    const Eigen::Vector3d mean = per_track[t].sum / per_track[t].n;
    int merged = -1;
    for (std::size_t p = 0; p < cloud.points.size() && merged < 0; ++p)
      if ((cloud.points[p] - mean).norm() < merge_distance_m) merged = static_cast<int>(p);
    if (merged < 0) {
      cloud.points.push_back(mean);
      cloud.tracks_of_point.push_back({t});
      per_point.push_back(per_track[t]);
    } else {
      per_point[merged].sum += per_track[t].sum;
      per_point[merged].n += per_track[t].n;
      cloud.points[merged] = per_point[merged].sum / per_point[merged].n;
      cloud.tracks_of_point[merged].push_back(t);
    }
  }
  return cloud;
}

KinematicModel SubjectTemplate(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud,
                               const TemplateFit& fit) {
  const KinematicModel scaled = ScaledModel(model, fit.segment_scale);
  const std::vector<Rigid3d> world_from_segment = SegmentPosesInWorld(scaled, fit.q);
  std::vector<Marker> markers = scaled.markers();
  for (int i = 0; i < scaled.NumMarkers(); ++i) {
    const int p = fit.point_of_marker.at(i);
    if (p < 0) continue;
    markers[i].offset_in_segment = world_from_segment[markers[i].segment].Inverse() * cloud.at(p);
  }
  return scaled.WithMarkers(std::move(markers));
}

}  // namespace mocap
