#include "core/triangulation.h"

#include <random>

#include <gtest/gtest.h>

namespace mocap {
namespace {

// Cameras on a circle of radius 4 m looking at the origin.
std::vector<Rigid3d> Ring(int n) {
  std::vector<Rigid3d> cams;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d centre(4 * std::cos(a), 1.5, 4 * std::sin(a));
    const Eigen::Vector3d z = (-centre).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
    Eigen::Matrix3d r;
    r.row(0) = x;
    r.row(1) = z.cross(x);
    r.row(2) = z;
    cams.push_back(Rigid3d::FromMatrix(r, -r * centre));
  }
  return cams;
}

TriangulationView ViewOf(const Rigid3d& cam, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = cam * point;
  return {cam, p.head<2>() / p.z()};
}

TEST(Triangulation, NoiseFreeViewsGiveThePointToMachinePrecision) {
  const Eigen::Vector3d point(0.3, 1.1, -0.2);
  std::vector<TriangulationView> views;
  for (const Rigid3d& cam : Ring(5)) views.push_back(ViewOf(cam, point));
  constexpr double kMaxErrorM = 1e-12;
  for (std::size_t n = 2; n <= views.size(); ++n) {
    const auto x = TriangulateDlt(std::span(views).first(n));
    ASSERT_TRUE(x);
    EXPECT_LT((*x - point).norm(), kMaxErrorM) << n << " views";
  }
}

TEST(Triangulation, NoisyViewsScatterAsTheNoiseOverTheRays) {
  const Eigen::Vector3d point(0, 1, 0);
  const std::vector<Rigid3d> cams = Ring(6);
  constexpr double kNoise = 1e-4;  // Normalised units: 0.14 px at f = 1400.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0, kNoise);
  double sum_sq = 0;
  constexpr int kTrials = 2000;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<TriangulationView> views;
    for (const Rigid3d& cam : cams) {
      TriangulationView v = ViewOf(cam, point);
      v.normalized_xy += Eigen::Vector2d(noise(rng), noise(rng));
      views.push_back(v);
    }
    sum_sq += (*TriangulateDlt(views) - point).squaredNorm();
  }
  // Each view constrains the two directions across its ray to ~ depth * noise (4.3 m * 1e-4 = 0.43 mm); six
  // views around the point give about 0.43 mm * sqrt(3 / (6 * 2 / 3)) = 0.37 mm RMS in 3-D. The bound allows
  // a factor 1.5 for the algebraic (not geometric) weighting of the DLT.
  const double rms_m = std::sqrt(sum_sq / kTrials);
  EXPECT_LT(rms_m, 1.5 * 0.37e-3);
  EXPECT_GT(rms_m, 0.5 * 0.37e-3);
}

TEST(Triangulation, DegenerateInputGivesNoPoint) {
  const std::vector<Rigid3d> cams = Ring(4);
  const Eigen::Vector3d point(0, 1, 0);
  const TriangulationView one[] = {ViewOf(cams[0], point)};
  EXPECT_FALSE(TriangulateDlt(one));
  // The same camera twice: parallel rays.
  const TriangulationView same[] = {ViewOf(cams[0], point), ViewOf(cams[0], point)};
  EXPECT_FALSE(TriangulateDlt(same));
  // Two opposite cameras whose rays meet behind one of them.
  TriangulationView behind[] = {ViewOf(cams[0], point), ViewOf(cams[2], point)};
  behind[1].normalized_xy.x() += 0.5;
  const auto x = TriangulateDlt(behind);
  if (x) {
    for (const TriangulationView& v : behind) EXPECT_GT((v.cam_from_world * *x).z(), 0);
  }
}

TEST(Triangulation, RayAngleOfOppositeCamerasIsPi) {
  const std::vector<Rigid3d> cams = Ring(4);
  EXPECT_NEAR(RayAngleRad(cams[0], cams[2], Eigen::Vector3d(0, 1.5, 0)), M_PI, 1e-12);
  EXPECT_NEAR(RayAngleRad(cams[0], cams[1], Eigen::Vector3d(0, 1.5, 0)), M_PI / 2, 1e-12);
}

// Cameras at unequal distances: the DLT's depth weighting is then far from the geometric one.
std::vector<Rigid3d> UnequalRing() {
  std::vector<Rigid3d> cams = Ring(6);
  for (int i = 0; i < 6; ++i) {
    const double scale = i % 2 == 0 ? 0.5 : 2.0;  // Centres at 2 m and 8 m from the axis.
    const Eigen::Vector3d centre = cams[i].Inverse().translation;
    const Eigen::Vector3d moved(centre.x() * scale, centre.y(), centre.z() * scale);
    cams[i].translation = -(cams[i].rotation * moved);
  }
  return cams;
}

TEST(Triangulation, RefinementOfNoiseFreeViewsKeepsThePoint) {
  const Eigen::Vector3d point(0.3, 1.1, -0.2);
  std::vector<TriangulationView> views;
  for (const Rigid3d& cam : UnequalRing()) views.push_back(ViewOf(cam, point));
  for (TriangulationView& v : views) v.pixels_per_unit = {1400, 1390};
  const auto x = RefineTriangulation(views, point + Eigen::Vector3d(0.01, -0.02, 0.015));
  ASSERT_TRUE(x);
  EXPECT_LT((*x - point).norm(), 1e-12);
  const auto y = Triangulate(views);
  ASSERT_TRUE(y);
  EXPECT_LT((*y - point).norm(), 1e-12);
}

TEST(Triangulation, RefinementReachesTheCramerRaoBoundWhereTheDltDoesNot) {
  const Eigen::Vector3d point(0, 1, 0);
  const std::vector<Rigid3d> cams = UnequalRing();
  constexpr double kFocalPx = 1400, kNoisePx = 0.2;
  // The bound: the inverse of the Fisher information sum J^T J / sigma^2 over the views (pixels).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (const Rigid3d& cam : cams) {
    const Eigen::Vector3d p = cam * point;
    Eigen::Matrix<double, 2, 3> d;
    d << 1 / p.z(), 0, -p.x() / (p.z() * p.z()), 0, 1 / p.z(), -p.y() / (p.z() * p.z());
    const Eigen::Matrix<double, 2, 3> j = kFocalPx * d * cam.rotation.toRotationMatrix();
    information += j.transpose() * j / (kNoisePx * kNoisePx);
  }
  const double bound_rms_m = std::sqrt(information.inverse().trace());
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, kNoisePx / kFocalPx);
  double dlt_sq = 0, refined_sq = 0;
  constexpr int kTrials = 4000;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<TriangulationView> views;
    for (const Rigid3d& cam : cams) {
      TriangulationView v = ViewOf(cam, point);
      v.normalized_xy += Eigen::Vector2d(noise(rng), noise(rng));
      v.pixels_per_unit = {kFocalPx, kFocalPx};
      views.push_back(v);
    }
    dlt_sq += (*TriangulateDlt(views) - point).squaredNorm();
    refined_sq += (*Triangulate(views) - point).squaredNorm();
  }
  const double dlt_rms_m = std::sqrt(dlt_sq / kTrials), refined_rms_m = std::sqrt(refined_sq / kTrials);
  // 4000 trials of a 3-D error: the RMS is known to about 1 / sqrt(2 * 3 * 4000) = 0.6% (one standard
  // error); 4% allows for that and the bias of the nonlinear estimator, far below the DLT's excess.
  EXPECT_NEAR(refined_rms_m, bound_rms_m, 0.04 * bound_rms_m) << "DLT " << dlt_rms_m;
  EXPECT_GT(dlt_rms_m, 1.5 * bound_rms_m);  // 2.0 measured with these cameras.
}

TEST(Triangulation, RefinementRejectsAPointBehindACamera) {
  const std::vector<Rigid3d> cams = Ring(4);
  const Eigen::Vector3d point(0, 1, 0);
  const TriangulationView views[] = {ViewOf(cams[0], point), ViewOf(cams[1], point)};
  const Eigen::Vector3d behind_cam0 = cams[0].Inverse() * Eigen::Vector3d(0, 0, -1);
  EXPECT_FALSE(RefineTriangulation(views, behind_cam0));
  const TriangulationView one[] = {ViewOf(cams[0], point)};
  EXPECT_FALSE(RefineTriangulation(one, point));
}

}  // namespace
}  // namespace mocap
