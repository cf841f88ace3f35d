#include "sim/rig_generator.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.h"
#include "core/units.h"
#include "sim/random.h"

namespace mocap::sim {

namespace {

double Draw(std::mt19937_64& rng, const Range& r) { return r.lo == r.hi ? r.lo : Uniform(rng, r.lo, r.hi); }

void CheckRange(const Range& r, const char* name) {
  MOCAP_CHECK(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi, name << " range needs lo <= hi");
}

}  // namespace

void RigOptions::Check() const {
  MOCAP_CHECK(num_cameras >= 1 && num_cameras <= 256, "num_cameras must be in [1, 256], got " << num_cameras);
  MOCAP_CHECK(!rings.empty() && rings.size() <= 2, "a rig has one or two rings, got " << rings.size());
  for (const RingOptions& r : rings) {
    MOCAP_CHECK(r.radius_m > 0, "ring radius_m must be positive, got " << r.radius_m);
    MOCAP_CHECK(r.fraction > 0, "ring fraction must be positive");
  }
  MOCAP_CHECK(width_px >= 16 && height_px >= 16, "image size must be at least 16 x 16 px");
  CheckRange(fx_px, "fx_px");
  MOCAP_CHECK(fx_px.lo > 0, "fx_px must be positive");
  CheckRange(principal_offset_px, "principal_offset_px");
  CheckRange(k1, "k1");
  CheckRange(k2, "k2");
  CheckRange(p1, "p1");
  CheckRange(p2, "p2");
  CheckRange(k3, "k3");
  MOCAP_CHECK(aspect_jitter >= 0 && aspect_jitter < 0.1, "aspect_jitter must be in [0, 0.1)");
  MOCAP_CHECK(aim_jitter_m >= 0 && azimuth_jitter_deg >= 0, "jitters must not be negative");
}

Rigid3d LookAt(const Eigen::Vector3d& centre_in_world, const Eigen::Vector3d& target_in_world) {
  const Eigen::Vector3d forward = target_in_world - centre_in_world;
  MOCAP_CHECK(forward.norm() > 1e-9, "a camera cannot look at its own centre");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_raw = z.cross(Eigen::Vector3d::UnitY());
  MOCAP_CHECK(x_raw.norm() > 1e-6, "a camera looking straight up or down has no defined image x axis");
  const Eigen::Vector3d x = x_raw.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d world_from_cam;
  world_from_cam << x, y, z;
  const Eigen::Matrix3d cam_from_world = world_from_cam.transpose();
  return Rigid3d::FromMatrix(cam_from_world, -(cam_from_world * centre_in_world));
}

CameraRig GenerateRig(const RigOptions& options, std::uint64_t seed) {
  options.Check();
  std::mt19937_64 rng = StreamRng(seed, "rig");
  double total_fraction = 0;
  for (const RingOptions& r : options.rings) total_fraction += r.fraction;
  std::vector<int> per_ring;
  int assigned = 0;
  for (std::size_t r = 0; r < options.rings.size(); ++r) {
    const int n =
        r + 1 == options.rings.size()
            ? options.num_cameras - assigned
            : static_cast<int>(std::lround(options.num_cameras * options.rings[r].fraction / total_fraction));
    per_ring.push_back(n);
    assigned += n;
  }
  CameraRig rig;
  for (std::size_t r = 0; r < options.rings.size(); ++r) {
    const RingOptions& ring = options.rings[r];
    for (int i = 0; i < per_ring[r]; ++i) {
      Camera c;
      char name[16];
      std::snprintf(name, sizeof(name), "cam%02d", rig.NumCameras() + 1);
      c.name = name;
      c.width_px = options.width_px;
      c.height_px = options.height_px;
      const double azimuth = 2 * std::numbers::pi * (i + 0.5 * r) / per_ring[r] +
                             Uniform(rng, -1, 1) * DegToRad(options.azimuth_jitter_deg);
      const Eigen::Vector3d centre(ring.radius_m * std::sin(azimuth), ring.height_m,
                                   ring.radius_m * std::cos(azimuth));
      const Eigen::Vector3d aim =
          options.aim_point_m + options.aim_jitter_m * Eigen::Vector3d(Uniform(rng, -1, 1),
                                                                       Uniform(rng, -1, 1),
                                                                       Uniform(rng, -1, 1));
      c.cam_from_world = LookAt(centre, aim);
      c.fx_px() = Draw(rng, options.fx_px);
      c.fy_px() = c.fx_px() * (1 + Uniform(rng, -1, 1) * options.aspect_jitter);
      c.cx_px() = 0.5 * (c.width_px - 1) + Draw(rng, options.principal_offset_px);
      c.cy_px() = 0.5 * (c.height_px - 1) + Draw(rng, options.principal_offset_px);
      c.SetDistortion({Draw(rng, options.k1), Draw(rng, options.k2), Draw(rng, options.p1),
                       Draw(rng, options.p2), Draw(rng, options.k3)});
      rig.cameras.push_back(c);
    }
  }
  rig.Check();
  return rig;
}

std::vector<std::string> RigWarnings(const CameraRig& rig, const Eigen::Vector3d& volume_min_m,
                                     const Eigen::Vector3d& volume_max_m) {
  std::vector<std::string> warnings;
  for (const Camera& c : rig.cameras) {
    const Eigen::Vector3d centre = c.CentreInWorld();
    if ((centre.array() > volume_min_m.array()).all() && (centre.array() < volume_max_m.array()).all()) {
      warnings.push_back("camera " + c.name + " is inside the capture volume");
    }
    int seen = 0;
    for (int i = 0; i < 27; ++i) {
      const Eigen::Vector3d s(i % 3 * 0.5, i / 3 % 3 * 0.5, i / 9 * 0.5);
      const Eigen::Vector3d p = volume_min_m + (volume_max_m - volume_min_m).cwiseProduct(s);
      const auto pixel = c.Project(p);
      if (pixel && c.InImage(*pixel)) ++seen;
    }
    if (seen == 0)
      warnings.push_back("camera " + c.name + " sees no part of the capture volume (looking away?)");
  }
  return warnings;
}

}  // namespace mocap::sim
