#include "apps/view_alignment.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace mocap::apps {

namespace {

// The points of the window of 2 radius + 1 frames around `centre`, edge frames repeated.
void AlignmentWindowPoints(std::span<const float> joints, int num_frames, int num_joints, int centre,
                           int radius, std::vector<Eigen::Vector3d>& points) {
  points.clear();
  for (int t = -radius; t <= radius; ++t) {
    const std::size_t f = std::clamp(centre + t, 0, num_frames - 1);
    for (int j = 0; j < num_joints; ++j) {
      const float* p = &joints[(f * num_joints + j) * 3];
      points.emplace_back(p[0], p[1], p[2]);
    }
  }
}

}  // namespace

std::vector<PlanarAlignment> AlignAlongPath(std::span<const float> joints_a, std::span<const float> joints_b,
                                            int num_joints, const std::vector<std::pair<int, int>>& path,
                                            int window_radius) {
  const std::size_t per_frame = static_cast<std::size_t>(num_joints) * 3;
  if (num_joints <= 0 || joints_a.size() % per_frame || joints_b.size() % per_frame || window_radius < 0)
    throw std::invalid_argument("AlignAlongPath: joint arrays of " + std::to_string(joints_a.size()) +
                                " and " + std::to_string(joints_b.size()) + " numbers do not hold " +
                                std::to_string(num_joints) + " joints per frame");
  const int frames_a = static_cast<int>(joints_a.size() / per_frame);
  const int frames_b = static_cast<int>(joints_b.size() / per_frame);
  const std::vector<double> weights((2 * window_radius + 1) * num_joints, 1.0 / num_joints);
  std::vector<PlanarAlignment> out;
  out.reserve(path.size());
  std::vector<Eigen::Vector3d> a, b;
  for (const auto& [fa, fb] : path) {
    if (fa < 0 || fa >= frames_a || fb < 0 || fb >= frames_b)
      throw std::invalid_argument("AlignAlongPath: cell (" + std::to_string(fa) + ", " + std::to_string(fb) +
                                  ") outside the frames (" + std::to_string(frames_a) + ", " +
                                  std::to_string(frames_b) + ")");
    AlignmentWindowPoints(joints_a, frames_a, num_joints, fa, window_radius, a);
    AlignmentWindowPoints(joints_b, frames_b, num_joints, fb, window_radius, b);
    out.push_back(AlignPointCloudsAboutY(a, b, weights));
  }
  return out;
}

}  // namespace mocap::apps
