// Acceptance on real motion capture (../shared/data): known warps of CMU 131_01 recovered by DTW, and
// excerpts of the CMU backflip found by subsequence DTW, for both local cost measures.
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/io/motion_file.h"
#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"
#include "similarity/subsequence_dtw.h"
#include "similarity/warping.h"
#include "tests/similarity/synthetic_motion.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// A monotone warp whose speed varies smoothly between 0.6x and 1.5x: b frame k shows A at time tau(k) (A
// frames), tau(0) = 0 and the last tau = num_frames_a - 1 exactly.
std::vector<double> KnownWarp(int num_frames_a) {
  std::vector<double> tau = {0};
  while (tau.back() < num_frames_a - 1) {
    const double speed = 1.05 + 0.44 * std::sin(2 * std::numbers::pi * static_cast<double>(tau.size()) / 290);
    tau.push_back(tau.back() + speed);
  }
  const double scale = (num_frames_a - 1) / tau.back();  // 1 - 0.1 % at most: speeds stay in [0.6, 1.5].
  for (double& t : tau) t *= scale;
  return tau;
}

CostOptions Measure(CostMeasure measure) {
  CostOptions options;
  options.measure = measure;
  options.points.window_radius = 5;
  return options;
}

TEST(RealMotion, DtwRecoversAKnownWarpOfCmu131_01) {
  MOCAP_TEST_DATA_PATH(path, "motion/cmu-131-bvh/131_01.bvh");
  const MotionFile file = ReadMotionFile(path);
  const Motion& a = file.motion;
  const std::vector<double> tau = KnownWarp(a.NumFrames());
  const Rigid3d moved(testing::RotationY(40 * std::numbers::pi / 180), Eigen::Vector3d(1.6, 0, 1.2));  // 2 m.
  const Motion b = testing::TransformMotion(ResampleMotion(a, tau, a.FrameRateHz()), moved);
  const PoseFeatures fa = ComputePoseFeatures(file.model, a), fb = ComputePoseFeatures(file.model, b);
  for (CostMeasure measure : {CostMeasure::kPoints, CostMeasure::kQuaternions}) {
    const DtwResult r = Dtw(ComputeCostMatrix(fa, fb, Measure(measure)));
    const std::vector<double> recovered = InverseWarpFunction(r.path, fb.NumFrames());
    double mean = 0, worst = 0;
    for (std::size_t k = 0; k < tau.size(); ++k) {
      const double e = std::abs(recovered[k] - tau[k]);
      mean += e / tau.size();
      worst = std::max(worst, e);
    }
    std::cout << "131_01 known warp, " << CostMeasureName(measure) << ": " << fa.NumFrames() << " x "
              << fb.NumFrames() << ", mean |error| " << mean << " frames, max " << worst << "\n";
    constexpr double kMaxMeanErrorFrames = 1, kMaxErrorFrames = 3;  // The acceptance bounds.
    EXPECT_LE(mean, kMaxMeanErrorFrames) << CostMeasureName(measure);
    EXPECT_LE(worst, kMaxErrorFrames) << CostMeasureName(measure);
  }
}

TEST(RealMotion, SubsequenceDtwFindsBackflipExcerpts) {
  MOCAP_TEST_DATA_PATH(amc, "motion/cmu-backflip-asfamc/backflip.amc");
  MOCAP_TEST_DATA_PATH(asf, "motion/cmu-backflip-asfamc/backflip.asf");
  const MotionFile file = ReadMotionFile(amc, asf);
  const PoseFeatures take = ComputePoseFeatures(file.model, file.motion);
  struct Excerpt {
    int first, last;
    double speed;
  };
  for (const Excerpt& e : {Excerpt{100, 159, 0.8}, Excerpt{30, 89, 1.25}, Excerpt{150, 229, 0.9}}) {
    std::vector<double> tau;
    for (double t = e.first; t <= e.last + 1e-9; t += e.speed) tau.push_back(t);
    const PoseFeatures query =
        ComputePoseFeatures(file.model, ResampleMotion(file.motion, tau, file.motion.FrameRateHz()));
    for (CostMeasure measure : {CostMeasure::kPoints, CostMeasure::kQuaternions}) {
      const SubsequenceDtwResult r = SubsequenceDtw(ComputeCostMatrix(query, take, Measure(measure)));
      ASSERT_FALSE(r.matches.empty());
      const SubsequenceMatch& best = r.matches.front();
      std::cout << "backflip " << e.first << "-" << e.last << " at " << e.speed << "x, "
                << CostMeasureName(measure) << ": found " << best.start << "-" << best.end << "\n";
      constexpr int kMaxOffsetFrames = 5;  // The acceptance bound.
      EXPECT_LE(std::abs(best.start - e.first), kMaxOffsetFrames)
          << e.first << ", " << CostMeasureName(measure);
      EXPECT_LE(std::abs(best.end - e.last), kMaxOffsetFrames) << e.last << ", " << CostMeasureName(measure);
    }
  }
}

}  // namespace
}  // namespace mocap
