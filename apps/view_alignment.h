// apps/view_alignment.h — the viewer's overlay of two motions: for each cell (a, b) of a DTW path, the
// optimal planar transform of d^p (similarity/point_cloud_distance.h: a rotation of B about the vertical y
// axis by theta, then a translation by (x0, 0, z0) on the floor) that puts B's joints over A's around frames
// a and b.
//
// Per cell, the two windows of frames a - rho .. a + rho and b - rho .. b + rho (frames past either end
// repeat the first or last frame, as d^p's), every joint weighted 1 / num_joints per frame (d^p's uniform
// default, similarity/joint_weights.h), aligned by AlignPointCloudsAboutY: the same transform that the
// value of d^p(a, b) is the residual of.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "similarity/point_cloud_distance.h"

namespace mocap::apps {

// joints_a and joints_b: frame-major x, y, z per joint (metres, world frame, Y up), num_joints joints in both
// (the same skeleton); every path cell within the frames of both. Throws std::invalid_argument when the sizes
// do not fit num_joints or a cell is out of range.
std::vector<PlanarAlignment> AlignAlongPath(std::span<const float> joints_a, std::span<const float> joints_b,
                                            int num_joints, const std::vector<std::pair<int, int>>& path,
                                            int window_radius = PointCloudDistanceOptions{}.window_radius);

}  // namespace mocap::apps
