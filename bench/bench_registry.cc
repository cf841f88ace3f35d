#include <chrono>
#include <cstdio>

#include "bench/bench.h"

namespace mocap::bench {

const std::vector<BenchStage>& BenchStages() {
  static const std::vector<BenchStage> stages = {
      {"core",
       "a 10M-observation take: bytes per observation, obs.csv write and read against memcpy and strtod",
       RunCoreBench},
      {"calib", "wand calibration of the default scenario (600 and 2000 frames): Schur against plain sparse",
       RunCalibBench},
      {"similarity", "cost matrices (d^p, d^q) and DTW against plain references", RunSimilarityBench},
      {"reconstruct",
       "unlabelled blobs to 3-D trajectories, 12-40 cameras x 40-160 markers: tracked against search only",
       RunReconstructBench},
      {"ik", "inverse kinematics of a full-body walk: analytic Levenberg-Marquardt against Ceres per frame",
       RunIkBench},
      {"retrieval",
       "HDM05 (and 10 moved copies): index queries against a linear scan, template search, subsequence DTW",
       RunRetrievalBench},
  };
  return stages;
}

std::string Format(const char* format, double a, double b, double c) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

double BestTimeS(const std::function<void()>& run, int min_runs, double min_seconds) {
  using Clock = std::chrono::steady_clock;
  double best = 1e300, total = 0;
  for (int k = 0; k < min_runs || total < min_seconds; ++k) {
    const auto start = Clock::now();
    run();
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    best = std::min(best, s);
    total += s;
    if (k > 1000) break;
  }
  return best;
}

}  // namespace mocap::bench
