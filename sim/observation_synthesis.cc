#include "sim/observation_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {

double PointSegmentDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

int Poisson(std::mt19937_64& rng, double mean) {
  if (mean <= 0) return 0;
  return std::poisson_distribution<int>(mean)(rng);
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

const char* BlobKindName(BlobKind kind) {
  switch (kind) {
    case BlobKind::kMarker:
      return "marker";
    case BlobKind::kMerged:
      return "merged";
    case BlobKind::kGhost:
      return "ghost";
    case BlobKind::kReflection:
      return "reflection";
  }
  return "?";
}

const char* HiddenReasonName(HiddenReason reason) {
  switch (reason) {
    case HiddenReason::kBehind:
      return "behind";
    case HiddenReason::kOutside:
      return "outside";
    case HiddenReason::kOccluded:
      return "occluded";
    case HiddenReason::kDropped:
      return "dropped";
  }
  return "?";
}

void ObservationOptions::Check() const {
  MOCAP_CHECK(std::isfinite(noise_px) && noise_px >= 0, "noise_px must not be negative, got " << noise_px);
  MOCAP_CHECK(dropout_rate >= 0 && dropout_rate <= 1, "dropout_rate must be in [0, 1], got " << dropout_rate);
  MOCAP_CHECK(min_blob_diameter_px >= 0, "min_blob_diameter_px must not be negative");
  MOCAP_CHECK(std::isfinite(ghost_rate) && ghost_rate >= 0 && ghost_rate <= 1000,
              "ghost_rate must be in [0, 1000], got " << ghost_rate);
  MOCAP_CHECK(std::isfinite(reflection_rate) && reflection_rate >= 0 && reflection_rate <= 100,
              "reflection_rate must be in [0, 100], got " << reflection_rate);
  MOCAP_CHECK(reflection_min_frames >= 1 && reflection_min_frames <= reflection_max_frames,
              "reflection frames need 1 <= min <= max");
  MOCAP_CHECK(near_m > 0, "near_m must be positive");
  MOCAP_CHECK(ghost_diameter_min_px > 0 && ghost_diameter_min_px <= ghost_diameter_max_px,
              "ghost diameters need 0 < min <= max");
}

bool SegmentsCloserThan(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                        const Eigen::Vector3d& q2, double radius) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  constexpr double kEps = 1e-18;
  if (a <= kEps && e <= kEps) return r.squaredNorm() < radius * radius;
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm() < radius * radius;
}

ObservationSynthesizer::ObservationSynthesizer(const CameraRig& rig, const ObservationOptions& options,
                                               double frame_rate_hz, std::uint64_t seed,
                                               const std::string& stream)
    : rig_(rig),
      options_(options),
      dropout_rng_(StreamRng(seed, stream + "/dropout")),
      noise_rng_(StreamRng(seed, stream + "/noise")),
      ghost_rng_(StreamRng(seed, stream + "/ghosts")),
      shuffle_rng_(StreamRng(seed, stream + "/shuffle")),
      diameter_rng_(StreamRng(seed, stream + "/diameters")),
      seed_(seed),
      stream_(stream),
      reflections_(rig.NumCameras()) {
  options_.Check();
  rig.Check();
  MOCAP_CHECK(frame_rate_hz > 0, "frame rate must be positive");
  out_.take.frame_rate_hz = frame_rate_hz;
  out_.take.cameras = rig.Names();
  for (const Camera& c : rig.cameras) out_.take.image_sizes.push_back(ImageSize{c.width_px, c.height_px});
  out_.marker_blobs_per_camera.assign(rig.NumCameras(), 0);
  for (const Camera& c : rig.cameras) invertible_.push_back(c.InvertibleRegion());
}

void ObservationSynthesizer::AddFrame(const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<double>& diameters_m,
                                      const std::vector<WorldCapsule>& occluders) {
  MOCAP_CHECK(points.size() == diameters_m.size(), "one diameter per point expected");
  const int frame = frame_++;
  const int n = static_cast<int>(points.size());
  ObservationCounts& counts = out_.counts;
  // Bounding spheres of the occluders, for a cheap rejection before the segment test.
  std::vector<Eigen::Vector3d> sphere_centre;
  std::vector<double> sphere_radius;
  for (const WorldCapsule& c : occluders) {
    sphere_centre.push_back(0.5 * (c.from + c.to));
    sphere_radius.push_back(0.5 * (c.to - c.from).norm() + c.radius_m);
  }
  struct Visible {
    int point;
    Eigen::Vector2d pixel;
    double diameter_px;
  };
  std::vector<Visible> visible;
  std::vector<int> parent;
  for (int ci = 0; ci < rig_.NumCameras(); ++ci) {
    const Camera& cam = rig_.cameras[ci];
    const Eigen::Vector3d centre = cam.CentreInWorld();
    ++counts.camera_frames;
    visible.clear();
    for (int i = 0; i < n; ++i) {
      ++counts.point_views;
      const Eigen::Vector3d p_cam = cam.cam_from_world * points[i];
      if (p_cam.z() < options_.near_m) {
        out_.hidden.push_back({frame, ci, i, HiddenReason::kBehind, -1});
        ++counts.behind;
        continue;
      }
      const Eigen::Vector2d xy(p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z());
      const auto pixel = cam.Project(points[i]);
      if (!invertible_[ci].Contains(xy) || !pixel || !cam.InImage(*pixel)) {
        out_.hidden.push_back({frame, ci, i, HiddenReason::kOutside, -1});
        ++counts.outside;
        continue;
      }
      int occluder = -2;
      if (options_.occlusion) {
        for (std::size_t k = 0; k < occluders.size(); ++k) {
          const WorldCapsule& c = occluders[k];
          const double r2 = c.radius_m * c.radius_m;
          if (PointSegmentDistanceSquared(sphere_centre[k], centre, points[i]) >=
              sphere_radius[k] * sphere_radius[k]) {
            continue;
          }
          if (PointSegmentDistanceSquared(points[i], c.from, c.to) < r2) continue;  // Inside: no occlusion.
          if (SegmentsCloserThan(centre, points[i], c.from, c.to, c.radius_m)) {
            occluder = c.segment;
            break;
          }
        }
      }
      if (occluder != -2) {
        out_.hidden.push_back({frame, ci, i, HiddenReason::kOccluded, occluder});
        ++counts.occluded;
        continue;
      }
      visible.push_back(
          {i, *pixel, std::max(options_.min_blob_diameter_px, cam.fx_px() * diameters_m[i] / p_cam.z())});
    }
    // Merge blobs closer than their mean diameter (union-find over pairs).
    const int m = static_cast<int>(visible.size());
    parent.resize(m);
    std::iota(parent.begin(), parent.end(), 0);
    if (options_.merging) {
      for (int a = 0; a < m; ++a) {
        for (int b = a + 1; b < m; ++b) {
          const double limit = 0.5 * (visible[a].diameter_px + visible[b].diameter_px);
          if ((visible[a].pixel - visible[b].pixel).squaredNorm() < limit * limit) {
            parent[Find(parent, a)] = Find(parent, b);
          }
        }
      }
    }
    std::vector<BlobTruth> blobs;
    for (int a = 0; a < m; ++a) {
      if (Find(parent, a) != a) continue;
      BlobTruth blob;
      double weight_sum = 0;
      Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
      for (int b = 0; b < m; ++b) {
        if (Find(parent, b) != a) continue;
        blob.points.push_back(visible[b].point);
        const double w = visible[b].diameter_px * visible[b].diameter_px;
        weighted += w * visible[b].pixel;
        weight_sum += w;
      }
      blob.diameter_px = std::sqrt(weight_sum);
      std::sort(blob.points.begin(), blob.points.end());
      if (blob.points.size() == 1) {
        blob.kind = BlobKind::kMarker;
        for (const Visible& v : visible) {
          if (v.point == blob.points[0]) blob.true_pixel_px = v.pixel;  // Exactly the projection.
        }
        ++counts.single_blobs;
      } else {
        blob.kind = BlobKind::kMerged;
        blob.true_pixel_px = weighted / weight_sum;
        ++counts.merged_blobs;
        counts.merged_points += static_cast<std::int64_t>(blob.points.size());
      }
      blobs.push_back(std::move(blob));
    }
    // Drop-outs, drawn for every blob in a fixed order so the stream does not depend on the rate.
    std::vector<BlobTruth> kept;
    for (BlobTruth& blob : blobs) {
      const double u = Uniform(dropout_rng_, 0, 1);
      if (u < options_.dropout_rate) {
        ++counts.dropped_blobs;
        for (int p : blob.points) {
          out_.hidden.push_back({frame, ci, p, HiddenReason::kDropped, -1});
          ++counts.dropped_points;
        }
      } else {
        kept.push_back(std::move(blob));
      }
    }
    out_.marker_blobs_per_camera[ci] += static_cast<std::int64_t>(kept.size());
    // Ghosts and reflections.
    const int num_ghosts = Poisson(ghost_rng_, options_.ghost_rate);
    for (int g = 0; g < num_ghosts; ++g) {
      BlobTruth blob;
      blob.kind = BlobKind::kGhost;
      blob.true_pixel_px = {Uniform(ghost_rng_, -0.5, cam.width_px - 0.5),
                            Uniform(ghost_rng_, -0.5, cam.height_px - 0.5)};
      blob.diameter_px =
          Uniform(diameter_rng_, options_.ghost_diameter_min_px, options_.ghost_diameter_max_px);
      kept.push_back(blob);
      ++counts.ghosts;
    }
    auto& active = reflections_[ci];
    const int num_new = Poisson(ghost_rng_, options_.reflection_rate);
    for (int r = 0; r < num_new; ++r) {
      Reflection reflection;
      reflection.pixel_px = {Uniform(ghost_rng_, -0.5, cam.width_px - 0.5),
                             Uniform(ghost_rng_, -0.5, cam.height_px - 0.5)};
      reflection.frames_left = std::uniform_int_distribution<int>(options_.reflection_min_frames,
                                                                  options_.reflection_max_frames)(ghost_rng_);
      reflection.id = next_reflection_id_++;
      std::mt19937_64 diameter_rng =
          StreamRng(seed_, stream_ + "/reflection/" + std::to_string(reflection.id));
      reflection.diameter_px =
          Uniform(diameter_rng, options_.ghost_diameter_min_px, options_.ghost_diameter_max_px);
      active.push_back(reflection);
      ++counts.reflections_started;
    }
    for (Reflection& reflection : active) {
      BlobTruth blob;
      blob.kind = BlobKind::kReflection;
      blob.true_pixel_px = reflection.pixel_px;
      blob.reflection_id = reflection.id;
      blob.diameter_px = reflection.diameter_px;
      kept.push_back(blob);
      ++counts.reflection_blobs;
      --reflection.frames_left;
    }
    std::erase_if(active, [](const Reflection& r) { return r.frames_left <= 0; });
    std::shuffle(kept.begin(), kept.end(), shuffle_rng_);
    for (BlobTruth& blob : kept) {
      Observation2d o;
      o.camera = static_cast<std::uint16_t>(ci);
      o.pixel_px = blob.true_pixel_px;
      if (blob.diameter_px > 0) o.SetDiameterPx(blob.diameter_px);
      if (options_.noise_px > 0) {
        o.pixel_px.x() += Gaussian(noise_rng_, options_.noise_px);
        o.pixel_px.y() += Gaussian(noise_rng_, options_.noise_px);
      }
      out_.take.observations.Add(frame, o);
      out_.blobs.push_back(std::move(blob));
    }
  }
}

SynthesizedTake ObservationSynthesizer::Finish() {
  out_.take.num_frames = frame_;
  out_.take.Check();
  return std::move(out_);
}

}  // namespace mocap::sim
