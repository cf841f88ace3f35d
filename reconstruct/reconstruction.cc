#include "reconstruct/reconstruction.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>
#include <tuple>

#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "reconstruct/frame_blobs.h"

namespace mocap {

void ReconstructionOptions::Check() const {
  new_points.Check();
  MOCAP_CHECK(track_gate_px > 0, "track_gate_px must be positive");
  MOCAP_CHECK(min_cameras_tracked >= 2, "min_cameras_tracked must be at least 2");
  MOCAP_CHECK(max_prediction_error_m > 0, "max_prediction_error_m must be positive");
  MOCAP_CHECK(max_gap_frames >= 0, "max_gap_frames must be >= 0");
  MOCAP_CHECK(max_speed_m_s > 0, "max_speed_m_s must be positive");
  MOCAP_CHECK(marker_diameter_m > 0, "marker_diameter_m must be positive");
  MOCAP_CHECK(merged_diameter_factor > 1, "merged_diameter_factor must be above 1");
}

const char* ObservationUseName(ObservationUse use) {
  switch (use) {
    case ObservationUse::kUnused:
      return "unused";
    case ObservationUse::kUsed:
      return "used";
    case ObservationUse::kMergedLeftOut:
      return "merged_left_out";
    case ObservationUse::kMergedUsed:
      return "merged_used";
  }
  return "?";
}

std::string ReconstructionSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << StageSummary::BriefReport("reconstruction") << "\n  " << num_frames << " frames, " << num_tracks
      << " tracks, " << num_points << " points (" << num_tracked_points << " tracked), "
      << mean_cameras_per_point << " cameras per point, residual " << mean_residual_m * 1000 << " mm, "
      << mean_reprojection_px << " px\n";
  if (num_merged_left_out + num_merged_used > 0)
    out << "  merged blobs flagged: " << num_merged_left_out << " left out of their point, "
        << num_merged_used << " kept (too few views without)\n";
  for (const ReconstructionCameraFigures& c : cameras)
    out << "  " << c.name << ": " << c.used << " of " << c.blobs << " blobs used, " << c.merged
        << " flagged merged\n";
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

namespace {

struct Track {
  int id = 0;
  int last_frame = -1, previous_frame = -1;  // Frames of the last two samples.
  Eigen::Vector3d last{0, 0, 0}, previous{0, 0, 0};
  Eigen::Vector3d Predict(int frame) const {
    if (previous_frame < 0) return last;
    const Eigen::Vector3d velocity = (last - previous) / (last_frame - previous_frame);
    return last + velocity * (frame - last_frame);
  }
};

struct Sample {
  int frame = 0, track = 0;
  RobustTriangulation point;
  CameraSet cameras;
};

}  // namespace

Reconstruction ReconstructTake(const Take& take, const CameraRig& rig, const ReconstructionOptions& options) {
  options.Check();
  const Stopwatch stopwatch;
  const CameraMapping mapping = MapTakeOntoRig(take.cameras, rig, "take", MissingRigCameras::kAllow);
  const EpipolarGeometry epipolar(rig);
  Reconstruction result;
  ReconstructionSummary& summary = result.summary;
  summary.num_frames = take.num_frames;
  summary.cameras.resize(rig.NumCameras());
  for (int k = 0; k < rig.NumCameras(); ++k) summary.cameras[k].name = rig.cameras[k].name;
  result.track_of_observation.assign(take.observations.size(), -1);
  result.use_of_observation.assign(take.observations.size(), ObservationUse::kUnused);

  std::vector<Track> live;
  std::vector<Sample> samples;
  int num_tracks = 0;
  RobustTriangulationOptions tracked_triangulation = options.new_points.triangulation;
  tracked_triangulation.min_views = std::max(tracked_triangulation.min_views, options.min_cameras_tracked);
  const int num_indexed = std::min(take.num_frames, take.observations.NumIndexedFrames());
  std::vector<std::tuple<double, int, int>> pairs;  // (error px, live track, blob).
  std::vector<TriangulationView> views;
  std::vector<char> track_has_camera;  // Reused from frame to frame.
  for (int frame = 0; frame < num_indexed; ++frame) {
    const auto observations = take.observations.Frame(frame);
    FrameBlobs blobs =
        MakeFrameBlobs(observations, take.observations.FrameBegin(frame), rig, mapping.rig_from_take);
    summary.num_not_undistorted += blobs.num_not_undistorted;
    for (const FrameBlob& b : blobs.blobs)
      ++summary.cameras[b.camera].blobs, ++summary.cameras[b.camera].rejected;
    // Flags the merged blobs among a point's blobs (`used`) and solves the point again without them when
    // min_views views are left; returns the flagged blobs, in or out of the solve as `used` then says.
    auto set_merged_aside = [&](RobustTriangulation& point, std::vector<int>& used,
                                const RobustTriangulationOptions& triangulation) {
      std::vector<int> merged, kept;
      for (int i : used) {
        const FrameBlob& b = blobs.blobs[i];
        const std::optional<double> diameter_px = take.observations[b.observation].DiameterPx();
        const CameraProjection& c = blobs.cameras[b.camera];
        const double depth_m = (c.rotation * point.point_in_world + c.translation).z();
        const double expected_px = c.pixels_per_unit.x() * options.marker_diameter_m / depth_m;
        const bool is_merged =
            diameter_px && depth_m > 0 && *diameter_px > options.merged_diameter_factor * expected_px;
        (is_merged ? merged : kept).push_back(i);
      }
      if (merged.empty() || static_cast<int>(kept.size()) < triangulation.min_views) return merged;
      views.clear();
      for (int i : kept) views.push_back(blobs.blobs[i].view);
      const auto again = TriangulateRobustly(views, triangulation, point.point_in_world);
      if (!again) return merged;
      for (int i : kept) blobs.blobs[i].free = true;
      used.clear();
      for (int v : again->views) used.push_back(kept[v]);
      for (int i : used) blobs.blobs[i].free = false;
      point = *again;
      return merged;
    };
    auto record = [&](int track, const RobustTriangulation& point, const std::vector<int>& used,
                      const std::vector<int>& merged) {
      Sample s{frame, track, point, {}};
      for (int i : used) {
        s.cameras.Insert(blobs.blobs[i].camera);
        result.track_of_observation[blobs.blobs[i].observation] = track;
        result.use_of_observation[blobs.blobs[i].observation] = ObservationUse::kUsed;
        ++summary.cameras[blobs.blobs[i].camera].used;
      }
      for (int i : merged) {
        const std::size_t o = blobs.blobs[i].observation;
        const bool in_solve = result.use_of_observation[o] == ObservationUse::kUsed;
        result.track_of_observation[o] = track;
        result.use_of_observation[o] =
            in_solve ? ObservationUse::kMergedUsed : ObservationUse::kMergedLeftOut;
        blobs.blobs[i].free = false;
        ++summary.cameras[blobs.blobs[i].camera].merged;
        ++(in_solve ? summary.num_merged_used : summary.num_merged_left_out);
        if (!in_solve) --summary.cameras[blobs.blobs[i].camera].rejected;
      }
      for (int i : used) --summary.cameras[blobs.blobs[i].camera].rejected;
      samples.push_back(std::move(s));
    };

    // 1. Tracked markers.
    const Stopwatch tracked_stopwatch;
    std::vector<Eigen::Vector3d> predictions(live.size());
    pairs.clear();
    for (std::size_t t = 0; t < live.size() && options.use_tracking; ++t) {
      predictions[t] = live[t].Predict(frame);
      for (int c = 0; c < rig.NumCameras(); ++c) {
        ForEachBlobNear(blobs, c, predictions[t], options.track_gate_px,
                        [&](int i, double e) { pairs.emplace_back(e, static_cast<int>(t), i); });
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<std::vector<int>> claimed(live.size());              // Blobs per live track.
    track_has_camera.assign(live.size() * rig.NumCameras(), false);  // [track * cameras + camera].
    for (const auto& [e, t, i] : pairs) {
      FrameBlob& b = blobs.blobs[i];
      if (!b.free || track_has_camera[t * rig.NumCameras() + b.camera]) continue;
      b.free = false;
      track_has_camera[t * rig.NumCameras() + b.camera] = true;
      claimed[t].push_back(i);
    }
    for (std::size_t t = 0; t < live.size(); ++t) {
      // Across a gap the prediction is weaker: the track needs as many cameras as a new marker.
      const int min_cameras =
          frame - live[t].last_frame > 1 ? options.new_points.min_cameras : options.min_cameras_tracked;
      if (static_cast<int>(claimed[t].size()) < min_cameras) {
        for (int i : claimed[t]) blobs.blobs[i].free = true;
        continue;
      }
      views.clear();
      for (int i : claimed[t]) views.push_back(blobs.blobs[i].view);
      RobustTriangulationOptions triangulation = tracked_triangulation;
      triangulation.min_views = std::max(triangulation.min_views, min_cameras);
      std::optional<RobustTriangulation> point = TriangulateRobustly(views, triangulation, predictions[t]);
      std::vector<int> used;
      if (point && (point->point_in_world - predictions[t]).norm() < options.max_prediction_error_m) {
        for (int v : point->views) used.push_back(claimed[t][v]);
      }
      for (int i : claimed[t]) blobs.blobs[i].free = true;
      if (used.empty()) continue;
      for (int i : used) blobs.blobs[i].free = false;
      // Cameras the prediction missed (it lags a fast marker) whose free blob agrees with the point join it.
      std::vector<int> joined = used;
      std::vector<bool> has_camera(rig.NumCameras(), false);
      for (int i : used) has_camera[blobs.blobs[i].camera] = true;
      for (int c = 0; c < rig.NumCameras(); ++c) {
        if (has_camera[c]) continue;
        const int i =
            NearestFreeBlob(blobs, c, point->point_in_world, options.new_points.reprojection_gate_px);
        if (i >= 0) joined.push_back(i);
      }
      if (joined.size() > used.size()) {
        views.clear();
        for (int i : joined) views.push_back(blobs.blobs[i].view);
        const auto more = TriangulateRobustly(views, triangulation, point->point_in_world);
        if (more && more->views.size() > used.size()) {
          for (int i : used) blobs.blobs[i].free = true;
          used.clear();
          for (int v : more->views) used.push_back(joined[v]);
          for (int i : used) blobs.blobs[i].free = false;
          point = more;
        }
      }
      const std::vector<int> merged = set_merged_aside(*point, used, triangulation);
      record(live[t].id, *point, used, merged);
      ++summary.num_tracked_points;
      Track& track = live[t];
      track.previous = track.last, track.previous_frame = track.last_frame;
      track.last = point->point_in_world, track.last_frame = frame;
    }
    summary.tracked_seconds += tracked_stopwatch.ElapsedS();

    // 2. New markers.
    const Stopwatch new_stopwatch;
    RobustTriangulationOptions new_triangulation = options.new_points.triangulation;
    new_triangulation.min_views = std::max(new_triangulation.min_views, options.new_points.min_cameras);
    for (FoundPoint& p : FindNewPoints(blobs, epipolar, options.new_points)) {
      const std::vector<int> merged = set_merged_aside(p.triangulation, p.blobs, new_triangulation);
      // A track of one sample from the frame before has no velocity to predict with: the nearest within
      // what max_speed_m_s allows in one frame takes the point as its second sample.
      Track* young = nullptr;
      double nearest_m = options.max_speed_m_s / take.frame_rate_hz;
      for (Track& t : live) {
        const double d = (t.last - p.triangulation.point_in_world).norm();
        const bool unpredicted = t.previous_frame < 0 || !options.use_tracking;
        if (unpredicted && t.last_frame == frame - 1 && d < nearest_m) young = &t, nearest_m = d;
      }
      if (young) {
        record(young->id, p.triangulation, p.blobs, merged);
        young->previous = young->last, young->previous_frame = young->last_frame;
        young->last = p.triangulation.point_in_world, young->last_frame = frame;
        continue;
      }
      Track track;
      track.id = num_tracks++;
      track.last = p.triangulation.point_in_world, track.last_frame = frame;
      record(track.id, p.triangulation, p.blobs, merged);
      live.push_back(track);
    }
    summary.new_point_seconds += new_stopwatch.ElapsedS();

    // 3. Ends.
    // A track of one sample has no velocity to carry it across a gap: it ends when the next frame misses it.
    std::erase_if(live, [&](const Track& t) {
      return frame - t.last_frame > (t.previous_frame < 0 ? 0 : options.max_gap_frames);
    });
  }

  std::vector<std::string> names;
  for (int t = 0; t < num_tracks; ++t) {
    char name[16];
    std::snprintf(name, sizeof name, "T%04d", t + 1);
    names.emplace_back(name);
  }
  result.trajectories = MarkerTrajectories(names, take.num_frames, take.frame_rate_hz);
  double sum_residual = 0, sum_px = 0, sum_cameras = 0;
  for (const Sample& s : samples) {
    MarkerSample m;
    m.position_in_world = s.point.point_in_world;
    m.residual_m = s.point.residual_m;
    m.cameras = s.cameras;
    result.trajectories.Set(s.frame, s.track, m);
    sum_residual += s.point.residual_m;
    sum_px += s.point.rms_reprojection_px;
    sum_cameras += s.cameras.Size();
    if (s.point.near_parallel) ++summary.num_near_parallel;
  }
  summary.num_tracks = num_tracks;
  summary.num_points = static_cast<long long>(samples.size());
  if (!samples.empty()) {
    summary.mean_residual_m = sum_residual / samples.size();
    summary.mean_reprojection_px = sum_px / samples.size();
    summary.mean_cameras_per_point = sum_cameras / samples.size();
  }
  summary.termination = Termination::kConverged;
  if (samples.empty()) {
    summary.termination = Termination::kFailed;
    summary.message = take.num_frames == 0 ? "no 3-D point was reconstructed: the take has no frames"
                      : take.observations.empty()
                          ? "no 3-D point was reconstructed: the take has no observations"
                          : "no 3-D point was reconstructed";
  }
  summary.elapsed_s = stopwatch.ElapsedS();
  return result;
}

}  // namespace mocap
