// Inverse kinematics of the simulator's motions on the full-body model, from exact or noisy marker positions
// with the true subject (subject calibration is tested on its own).
#include "ik/inverse_kinematics.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "sim/procedural_motions.h"
#include "sim/subject.h"
#include "tests/ik/simulated_markers.h"

namespace mocap {
namespace {

using testing::FullBody;
using testing::MarkersOf;
using testing::Observed;

struct AngleErrors {
  double rms_deg = 0;
  std::vector<double> per_joint_rms_deg;
};

// Geodesic angle between estimated and true local rotations, per joint and over all (root included).
AngleErrors CompareAngles(const Motion& estimate, const Motion& truth) {
  AngleErrors e;
  const int joints = truth.NumJoints();
  e.per_joint_rms_deg.assign(joints, 0);
  double sum = 0;
  for (int f = 0; f < truth.NumFrames(); ++f)
    for (int j = 0; j < joints; ++j) {
      const double a = estimate.LocalRotation(f, j).angularDistance(truth.LocalRotation(f, j)) * 180 / M_PI;
      e.per_joint_rms_deg[j] += a * a;
      sum += a * a;
    }
  for (double& x : e.per_joint_rms_deg) x = std::sqrt(x / truth.NumFrames());
  e.rms_deg = std::sqrt(sum / (double(joints) * truth.NumFrames()));
  return e;
}

// Exact markers: the true pose to rounding in every observed joint; the toes, which carry no marker, stay at
// rest.
TEST(InverseKinematics, ExactMarkersGiveTheTruePose) {
  const KinematicModel model = FullBody();
  const Motion walk = sim::Walk(model, {}, 120);
  InverseKinematicsOptions exact;
  exact.rest_prior_sd_rad = 0;  // No prior: the markers alone.
  const InverseKinematics ik = SolveInverseKinematics(model, MarkersOf(model, walk, 0, 1), exact);
  ASSERT_TRUE(ik.summary.IsUsable()) << ik.summary.message;
  EXPECT_EQ(ik.summary.num_solved, walk.NumFrames());
  EXPECT_LT(ik.summary.rms_m, 1e-6);
  const AngleErrors e = CompareAngles(ik.motion, walk);
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (!Observed(model, j)) continue;
    // Lumbar and thorax in series: the thorax markers fix their sum to rounding, the split only through the
    // thorax origin's small shift, to about 0.4 degrees.
    EXPECT_LT(e.per_joint_rms_deg[j], 0.5) << model.joint(j).name;
  }
}

// 1 mm noise per axis: the observed joints within the 2 degrees; the same result with 1 and 2
// threads (fixed chunks).
TEST(InverseKinematics, OneMillimetreNoiseStaysWithinTwoDegrees) {
  const KinematicModel model = FullBody();
  const Motion walk = sim::Walk(model, {}, 120);
  const MarkerTrajectories markers = MarkersOf(model, walk, 1e-3, 2);
  InverseKinematicsOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  one.chunk_frames = two.chunk_frames = 100;
  const InverseKinematics a = SolveInverseKinematics(model, markers, one);
  const InverseKinematics b = SolveInverseKinematics(model, markers, two);
  for (int f = 0; f < walk.NumFrames(); ++f) ASSERT_EQ(a.q[f], b.q[f]) << "frame " << f;
  const AngleErrors e = CompareAngles(a.motion, walk);
  double sum = 0;
  int n = 0;
  for (int j = 0; j < model.NumJoints(); ++j)
    if (Observed(model, j)) sum += e.per_joint_rms_deg[j] * e.per_joint_rms_deg[j], ++n;
  std::printf("%s  observed joints' angles RMS %.3f deg\n", a.summary.BriefReport().c_str(),
              std::sqrt(sum / n));
  EXPECT_LT(std::sqrt(sum / n), 2.0);
  EXPECT_LT(a.summary.rms_m, 1.5e-3);
}

// One marker in a hundred swapped with a neighbour on the same frame: the robust loss keeps the pose; 20% of
// markers missing at random: still solved every frame.
TEST(InverseKinematics, SwappedAndMissingMarkers) {
  const KinematicModel model = FullBody();
  const Motion walk = sim::Walk(model, {}, 120);
  MarkerTrajectories swapped = MarkersOf(model, walk, 1e-3, 4), missing = swapped;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  // Each marker's neighbour: the nearest other marker at rest.
  const std::vector<Eigen::Vector3d> rest = ModelMarkerPositions(model, Neutral(model));
  std::vector<int> neighbour(model.NumMarkers());
  for (int i = 0; i < model.NumMarkers(); ++i) {
    double best = 1e9;
    for (int k = 0; k < model.NumMarkers(); ++k)
      if (k != i && (rest[k] - rest[i]).norm() < best) best = (rest[k] - rest[i]).norm(), neighbour[i] = k;
  }
  for (int f = 0; f < walk.NumFrames(); ++f)
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (u(rng) < 0.01) {
        const MarkerSample a = *swapped.At(f, i);
        swapped.Set(f, i, *swapped.At(f, neighbour[i]));
        swapped.Set(f, neighbour[i], a);
      }
      if (u(rng) < 0.2) missing.SetMissing(f, i);
    }
  auto observed_rms = [&](const Motion& m) {
    const AngleErrors e = CompareAngles(m, walk);
    double sum = 0;
    int n = 0;
    for (int j = 0; j < model.NumJoints(); ++j)
      if (Observed(model, j)) sum += e.per_joint_rms_deg[j] * e.per_joint_rms_deg[j], ++n;
    return std::sqrt(sum / n);
  };
  const InverseKinematics a = SolveInverseKinematics(model, swapped, {});
  const InverseKinematics b = SolveInverseKinematics(model, missing, {});
  std::printf("swapped 1%%: %.3f deg; missing 20%%: %.3f deg\n", observed_rms(a.motion),
              observed_rms(b.motion));
  EXPECT_LT(observed_rms(a.motion), 2.0);
  EXPECT_LT(observed_rms(b.motion), 3.0);
  EXPECT_EQ(b.summary.num_solved, walk.NumFrames());
}

// Frames that start from an initial pose (here every frame: chunks of one) without three markers on the
// root are placed from all their markers instead: counted and reported, and the pose is still found.
TEST(InverseKinematics, FramesWithoutThreeRootMarkersFallBackAndSaySo) {
  const KinematicModel model = FullBody();
  const Motion walk = sim::Walk(model, {}, 120);
  MarkerTrajectories markers = MarkersOf(model, walk, 0, 5);
  constexpr int kFirst = 10, kLast = 20;
  for (int f = kFirst; f <= kLast; ++f)
    for (int i = 0; i < model.NumMarkers(); ++i)
      if (model.marker(i).segment == 0 && i % 2 == 0) markers.SetMissing(f, i);  // Two of the four left.
  InverseKinematicsOptions options;
  options.chunk_frames = 1;
  options.rest_prior_sd_rad = 0;
  const InverseKinematics ik = SolveInverseKinematics(model, markers, options);
  EXPECT_EQ(ik.summary.num_root_fallbacks, kLast - kFirst + 1);
  bool warned = false;
  for (const std::string& w : ik.summary.warnings)
    warned |= w.find("fewer than three root markers") != std::string::npos;
  EXPECT_TRUE(warned);
  for (int f = kFirst; f <= kLast; ++f) {
    EXPECT_TRUE(ik.frames[f].solved) << f;
    EXPECT_LT(ik.frames[f].rms_m, 1e-4)
        << f;  // Exact markers: the fit is exact, the fallback only starts it.
  }
}

}  // namespace
}  // namespace mocap
