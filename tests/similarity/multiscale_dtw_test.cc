#include "similarity/multiscale_dtw.h"

#include <cmath>

#include <gtest/gtest.h>

#include "similarity/warping.h"
#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

TEST(MultiscaleDtw, StaysCloseToTheExactPathOnAWarpedMotion) {
  const KinematicModel model = testing::SmallBody();
  const Motion ma = testing::SmoothRandomMotion(model, 600, 51);
  std::vector<double> times;
  for (double t = 0; t < 599; t += 0.8 + 0.4 * std::sin(times.size() * 0.02)) times.push_back(t);
  const Motion mb = ResampleMotion(ma, times, 60);
  const PoseFeatures a = ComputePoseFeatures(model, ma), b = ComputePoseFeatures(model, mb);
  for (CostMeasure measure : {CostMeasure::kPoints, CostMeasure::kQuaternions}) {
    CostOptions cost;
    cost.measure = measure;
    const DtwResult exact = Dtw(ComputeCostMatrix(a, b, cost));
    MultiscaleDtwOptions options;
    options.coarsest_frames = 100;
    options.corridor_radius = 4;
    MultiscaleDtwSummary summary;
    const DtwResult approx = MultiscaleDtw(a, b, cost, {}, options, &summary);
    EXPECT_EQ(summary.levels, 4);
    EXPECT_TRUE(IsWarpingPath(approx.path, a.NumFrames(), b.NumFrames()));
    EXPECT_GE(approx.total_cost, exact.total_cost * (1 - 1e-12));  // The exact path is optimal.
    // A smooth, well-separated warp: the corridor contains the optimum, so the result is (nearly) exact.
    EXPECT_LE(approx.total_cost, exact.total_cost * 1.01) << CostMeasureName(measure);
    const PathDeviation d = ComparePaths(exact.path, approx.path, a.NumFrames());
    EXPECT_LE(d.mean_abs_frames, 0.5) << CostMeasureName(measure);
    EXPECT_LT(summary.cells_evaluated, a.NumFrames() * static_cast<std::int64_t>(b.NumFrames()) / 3);
  }
}

}  // namespace
}  // namespace mocap
