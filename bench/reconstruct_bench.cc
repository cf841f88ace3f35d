// `mocap bench reconstruct`: unlabelled blobs to 3-D trajectories (reconstruct/reconstruction.h) on synthetic
// takes of a walking cloud of markers seen by the simulator's lab rig (sigma 0.15 px, the lab's ghost rate of
// 0.02 per camera frame, drop-outs and merging; no occlusion): frames per second on one core with tracking
// (the fast path: most markers are claimed by their prediction) against the plain reference (every frame
// from the epipolar new-point search alone), for 12 and 40 cameras and 40 and 160 markers. Both must find the
// same points; the note says how many each found per frame.
#include <cmath>
#include <random>
#include <vector>

#include "bench/bench.h"
#include "reconstruct/reconstruction.h"
#include "sim/observation_synthesis.h"
#include "sim/rig_generator.h"

namespace mocap::bench {

namespace {

struct SyntheticCapture {
  CameraRig rig;
  Take take;
};

// Markers in a body-sized cloud (0.5 x 1.7 x 0.3 m) walking along x at 1.2 m/s, each swinging on its own
// (amplitude 2-15 cm, 0.8-2 Hz), 14 mm across.
SyntheticCapture WalkingCloud(int num_cameras, int num_markers, int num_frames) {
  SyntheticCapture c;
  sim::RigOptions rig_options;
  rig_options.num_cameras = num_cameras;
  c.rig = sim::GenerateRig(rig_options, 1);
  sim::ObservationOptions observation;
  observation.noise_px = 0.15;
  observation.ghost_rate = 0.02;
  observation.dropout_rate = 0.002;
  constexpr double kRateHz = 120;
  sim::ObservationSynthesizer synthesizer(c.rig, observation, kRateHz, 1, "bench/reconstruct");
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  struct Swing {
    Eigen::Vector3d base, amplitude;
    double frequency_hz, phase;
  };
  std::vector<Swing> swings;
  for (int m = 0; m < num_markers; ++m) {
    swings.push_back({Eigen::Vector3d(0.5 * u(rng) - 0.25, 0.1 + 1.6 * u(rng), 0.3 * u(rng) - 0.15),
                      Eigen::Vector3d(0.02 + 0.13 * u(rng), 0.02 + 0.05 * u(rng), 0.02 + 0.05 * u(rng)),
                      0.8 + 1.2 * u(rng), 2 * M_PI * u(rng)});
  }
  const std::vector<double> diameters(num_markers, 0.014);
  std::vector<Eigen::Vector3d> points(num_markers);
  for (int f = 0; f < num_frames; ++f) {
    const double t = f / kRateHz;
    for (int m = 0; m < num_markers; ++m) {
      const Swing& s = swings[m];
      points[m] = s.base + Eigen::Vector3d(1.2 * t - 1.5, 0, 0) +
                  s.amplitude * std::sin(2 * M_PI * s.frequency_hz * t + s.phase);
    }
    synthesizer.AddFrame(points, diameters, {});
  }
  c.take = synthesizer.Finish().take;
  return c;
}

}  // namespace

std::vector<BenchFigure> RunReconstructBench(const BenchOptions& options) {
  const int frames = options.quick ? 30 : 240;
  std::vector<BenchFigure> figures;
  for (const auto& [cameras, markers] :
       std::vector<std::pair<int, int>>{{12, 40}, {12, 160}, {40, 40}, {40, 160}}) {
    if (options.quick && (cameras > 12 || markers > 40)) continue;
    const SyntheticCapture c = WalkingCloud(cameras, markers, frames);
    ReconstructionOptions fast, plain;
    plain.use_tracking = false;
    Reconstruction fast_result, plain_result;
    const double fast_s =
        BestTimeS([&] { fast_result = ReconstructTake(c.take, c.rig, fast); }, options.quick ? 1 : 2, 0);
    const double plain_s =
        BestTimeS([&] { plain_result = ReconstructTake(c.take, c.rig, plain); }, options.quick ? 1 : 1, 0);
    const double blobs_per_frame = static_cast<double>(c.take.observations.size()) / frames;
    BenchFigure f{Format("%.0f cameras x %.0f markers, tracked", cameras, markers),
                  fast_s,
                  static_cast<double>(frames),
                  "frames",
                  "new-point search every frame",
                  plain_s,
                  Format("%.0f blobs per frame; points per frame %.1f (tracked) and %.1f (search only)",
                         blobs_per_frame, double(fast_result.summary.num_points) / frames,
                         double(plain_result.summary.num_points) / frames)};
    f.values["blobs_per_frame"] = blobs_per_frame;
    f.values["tracked_share"] =
        fast_result.summary.num_points
            ? double(fast_result.summary.num_tracked_points) / fast_result.summary.num_points
            : 0;
    f.values["tracked_seconds"] = fast_result.summary.tracked_seconds;
    f.values["new_point_seconds"] = fast_result.summary.new_point_seconds;
    figures.push_back(f);
  }
  return figures;
}

}  // namespace mocap::bench
