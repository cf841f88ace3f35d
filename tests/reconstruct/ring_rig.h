// tests/reconstruct/ring_rig.h — n identical cameras (1920 x 1080, f = 1400 px, no distortion) on a circle of
// radius 4 m at 1.5 m height, each looking at the circle's centre.
#pragma once

#include <cmath>

#include "core/camera_rig.h"

namespace mocap::testing {

inline CameraRig RingRig(int n) {
  CameraRig rig;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d centre(4 * std::cos(a), 1.5, 4 * std::sin(a));
    const Eigen::Vector3d z = (Eigen::Vector3d(0, 1.5, 0) - centre).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
    Eigen::Matrix3d r;
    r.row(0) = x;
    r.row(1) = z.cross(x);
    r.row(2) = z;
    Camera c;
    c.name = "cam" + std::to_string(i + 1);
    c.width_px = 1920;
    c.height_px = 1080;
    c.fx_px() = c.fy_px() = 1400;
    c.cx_px() = 959.5;
    c.cy_px() = 539.5;
    c.cam_from_world = Rigid3d::FromMatrix(r, -r * centre);
    rig.cameras.push_back(c);
  }
  return rig;
}

}  // namespace mocap::testing
