// tests/ik/simulated_markers.h — what the IK tests share: the full-body model, a motion's marker positions
// with Gaussian noise, and which joints the marker set observes.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "core/marker_trajectories.h"
#include "tests/testing/test_data.h"

namespace mocap::testing {

// The markers of a motion, with Gaussian noise of noise_m per axis.
inline MarkerTrajectories MarkersOf(const KinematicModel& model, const Motion& motion, double noise_m,
                                    std::uint64_t seed) {
  MarkerTrajectories t(model.MarkerNames(), motion.NumFrames(), motion.FrameRateHz());
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, noise_m);
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::vector<Eigen::Vector3d> x =
        MarkerPositionsInWorld(model, SegmentPosesInWorld(model, motion, f));
    for (int i = 0; i < model.NumMarkers(); ++i) {
      MarkerSample s;
      s.position_in_world = x[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      t.Set(f, i, s);
    }
  }
  return t;
}

// Joints whose angles the marker set observes (a marker on the segment or below it): on the full-body model
// all but the toes.
inline bool Observed(const KinematicModel& model, int joint) {
  for (const Marker& m : model.markers())
    for (int j = m.segment; j >= 0; j = model.joint(j).parent)
      if (j == joint) return true;
  return false;
}

}  // namespace mocap::testing
