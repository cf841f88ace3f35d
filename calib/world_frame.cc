#include "calib/world_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "core/triangulation.h"

namespace mocap {

namespace {

struct Blob {
  Eigen::Vector2d pixel_px;
  TriangulationView view;  // Undistorted, weighted by the focal lengths.
};

struct Cluster {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  int last_frame = -1;
  int frames = 0;
  Eigen::Vector3d Mean() const { return sum / count; }
};

// Points seen by min_cameras or more cameras in one frame; blobs[c] are camera c's blobs (rig order). The
// points at `seeds` (the static points of the frames before) are solved first from the blobs nearest their
// projections; the search over camera pairs then runs on the blobs they leave (new points, ghosts).
std::vector<Eigen::Vector3d> FramePoints(const CameraRig& rig, const std::vector<std::vector<Blob>>& blobs,
                                         const std::vector<Eigen::Vector3d>& seeds,
                                         const WorldFrameOptions& options) {
  std::vector<Eigen::Vector3d> points;
  const int n = rig.NumCameras();
  std::vector<std::vector<bool>> used(n);
  for (int c = 0; c < n; ++c) used[c].assign(blobs[c].size(), false);
  auto nearest = [&](int c, const Eigen::Vector3d& x) -> int {
    const auto pixel = rig.cameras[c].Project(x);
    if (!pixel) return -1;
    int best = -1;
    double best_d = options.max_reprojection_px;
    for (std::size_t i = 0; i < blobs[c].size(); ++i) {
      const double d = (blobs[c][i].pixel_px - *pixel).norm();
      if (!used[c][i] && d < best_d) best = static_cast<int>(i), best_d = d;
    }
    return best;
  };
  // The point that the blobs nearest x's projections give, kept (and its blobs used) unless known.
  auto solve_at = [&](const Eigen::Vector3d& x) {
    std::vector<TriangulationView> views;
    std::vector<std::pair<int, int>> taken;
    for (int c = 0; c < n; ++c) {
      const int i = nearest(c, x);
      if (i >= 0) views.push_back(blobs[c][i].view), taken.emplace_back(c, i);
    }
    if (static_cast<int>(views.size()) < options.min_cameras) return;
    const auto refined = Triangulate(views);
    if (!refined) return;
    const bool known = std::any_of(points.begin(), points.end(), [&](const Eigen::Vector3d& p) {
      return (p - *refined).norm() < options.cluster_radius_m;
    });
    if (known) return;
    points.push_back(*refined);
    for (const auto& [c, i] : taken) used[c][i] = true;
  };
  for (const Eigen::Vector3d& seed : seeds) solve_at(seed);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      for (std::size_t i = 0; i < blobs[a].size(); ++i) {
        for (std::size_t j = 0; j < blobs[b].size(); ++j) {
          if (used[a][i] || used[b][j]) continue;
          const TriangulationView pair[] = {blobs[a][i].view, blobs[b][j].view};
          const auto x = TriangulateDlt(pair);
          if (!x || nearest(a, *x) < 0 || nearest(b, *x) < 0) continue;
          solve_at(*x);
        }
      }
    }
  }
  return points;
}

}  // namespace

void LFrameGeometry::Check() const {
  MOCAP_CHECK(points_m.size() >= 3, "an L-frame needs three or more points, got " << points_m.size());
  for (const Eigen::Vector3d& p : points_m) MOCAP_CHECK(p.allFinite(), "L-frame points must be finite");
  bool spread = false;
  for (std::size_t i = 2; i < points_m.size(); ++i)
    spread = spread || (points_m[1] - points_m[0]).cross(points_m[i] - points_m[0]).norm() > 1e-4;
  MOCAP_CHECK(spread, "the L-frame's points must not be collinear");
  MOCAP_CHECK(std::isfinite(marker_height_m), "L-frame marker_height_m must be finite");
}

void WorldFrameOptions::Check() const {
  lframe.Check();
  MOCAP_CHECK(max_reprojection_px > 0, "max_reprojection_px must be positive");
  MOCAP_CHECK(min_cameras >= 2, "min_cameras must be >= 2");
  MOCAP_CHECK(cluster_radius_m > 0, "cluster_radius_m must be positive");
  MOCAP_CHECK(min_frame_fraction > 0 && min_frame_fraction <= 1, "min_frame_fraction must be in (0, 1]");
  MOCAP_CHECK(max_fit_rms_m > 0, "max_fit_rms_m must be positive");
}

CameraRig TransformRig(const CameraRig& rig, const Rigid3d& new_from_old) {
  CameraRig out = rig;
  const Rigid3d old_from_new = new_from_old.Inverse();
  for (Camera& c : out.cameras) c.cam_from_world = c.cam_from_world * old_from_new;
  return out;
}

WorldFrame WorldFrameFromLFrame(const CameraRig& rig, const Take& take, const WorldFrameOptions& options) {
  options.Check();
  const Stopwatch stopwatch;
  WorldFrame out;
  WorldFrameSummary& summary = out.summary;
  // Every return below sets the time first.
  const auto finish = [&](WorldFrame& frame) -> WorldFrame& {
    frame.summary.elapsed_s = stopwatch.ElapsedS();
    return frame;
  };
  summary.num_frames = take.num_frames;
  const CameraMapping mapping = MapTakeOntoRig(take.cameras, rig, "L-frame take", MissingRigCameras::kAllow);
  // Static points of every frame, clustered over the take.
  std::vector<Cluster> clusters;
  int frames_with_blobs = 0;
  for (int frame = 0; frame < take.observations.NumIndexedFrames(); ++frame) {
    const std::span<const Observation2d> obs = take.observations.Frame(frame);
    if (obs.empty()) continue;
    ++frames_with_blobs;
    std::vector<std::vector<Blob>> blobs(rig.NumCameras());
    for (const Observation2d& o : obs) {
      const int k = mapping.rig_from_take[o.camera];
      if (const auto view = TriangulationViewOf(rig.cameras[k], o.pixel_px))
        blobs[k].push_back({o.pixel_px, *view});
    }
    std::vector<Eigen::Vector3d> seeds;
    for (const Cluster& c : clusters) seeds.push_back(c.Mean());
    for (const Eigen::Vector3d& p : FramePoints(rig, blobs, seeds, options)) {
      auto it = std::find_if(clusters.begin(), clusters.end(), [&](const Cluster& c) {
        return (c.Mean() - p).norm() < options.cluster_radius_m;
      });
      if (it == clusters.end()) it = clusters.insert(clusters.end(), Cluster{});
      it->sum += p;
      ++it->count;
      if (it->last_frame != frame) ++it->frames, it->last_frame = frame;
    }
  }
  std::vector<Eigen::Vector3d> candidates;
  for (const Cluster& c : clusters) {
    if (c.frames >= options.min_frame_fraction * std::max(frames_with_blobs, 1))
      candidates.push_back(c.Mean());
  }
  summary.num_clusters = static_cast<int>(candidates.size());
  const std::vector<Eigen::Vector3d>& known = options.lframe.points_m;
  const int m = static_cast<int>(known.size());
  if (static_cast<int>(candidates.size()) < m) {
    summary.termination = Termination::kFailed;
    summary.message = "found " + std::to_string(candidates.size()) + " static points seen by " +
                      std::to_string(options.min_cameras) + "+ cameras; the L-frame has " + std::to_string(m);
    return finish(out);
  }
  if (candidates.size() > 12) {
    summary.termination = Termination::kFailed;
    summary.message =
        "found " + std::to_string(candidates.size()) + " static points: too many to tell the L-frame";
    return finish(out);
  }
  Eigen::MatrixXd world(3, m);
  for (int i = 0; i < m; ++i) {
    world.col(i) = known[i];
    world(1, i) += options.lframe.marker_height_m;
  }
  // Every ordered choice of m candidates; the best rigid fit.
  double best_rms = std::numeric_limits<double>::infinity();
  Eigen::Matrix4d best_rig_from_world = Eigen::Matrix4d::Identity();
  std::vector<int> choice(m, 0), best_choice;
  std::vector<bool> used(candidates.size(), false);
  Eigen::MatrixXd measured(3, m);
  const auto search = [&](auto&& self, int depth) -> void {
    if (depth == m) {
      for (int i = 0; i < m; ++i) measured.col(i) = candidates[choice[i]];
      const Eigen::MatrixXd t = Eigen::umeyama(world, measured, false);
      const Eigen::MatrixXd fitted =
          (t.topLeftCorner(3, 3) * world).colwise() + t.topRightCorner(3, 1).col(0);
      const double rms = std::sqrt((fitted - measured).colwise().squaredNorm().mean());
      if (rms < best_rms) best_rms = rms, best_rig_from_world = t, best_choice = choice;
      return;
    }
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (used[c]) continue;
      used[c] = true;
      choice[depth] = static_cast<int>(c);
      self(self, depth + 1);
      used[c] = false;
    }
  };
  search(search, 0);
  summary.fit_rms_m = best_rms;
  for (int i = 0; i < m; ++i) {
    summary.markers_in_rig.push_back(candidates[best_choice[i]]);
    const Eigen::Vector3d fitted =
        best_rig_from_world.topLeftCorner<3, 3>() * world.col(i) + best_rig_from_world.topRightCorner<3, 1>();
    summary.fit_max_m = std::max(summary.fit_max_m, (fitted - candidates[best_choice[i]]).norm());
  }
  if (!(best_rms <= options.max_fit_rms_m)) {
    summary.termination = Termination::kFailed;
    summary.message = "no choice of static points fits the L-frame within " +
                      std::to_string(options.max_fit_rms_m * 1000) + " mm RMS (best " +
                      std::to_string(best_rms * 1000) + " mm)";
    return finish(out);
  }
  const Rigid3d rig_from_world = Rigid3d::FromMatrix(best_rig_from_world.topLeftCorner<3, 3>(),
                                                     best_rig_from_world.topRightCorner<3, 1>());
  out.world_from_rig = rig_from_world.Inverse();
  summary.termination = Termination::kConverged;
  return finish(out);
}

}  // namespace mocap
