#include "similarity/motion_template.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "similarity/dtw.h"
#include "similarity/subsequence_dtw.h"

namespace mocap {
namespace {

// Mean absolute difference of the rows of a (M x K) and b (N x K).
CostMatrix MeanAbsoluteCost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  CostMatrix c(a.rows(), b.rows());
  const double k = static_cast<double>(a.cols());
  for (Eigen::Index t = 0; t < a.rows(); ++t)
    for (Eigen::Index s = 0; s < b.rows(); ++s) c(t, s) = (a.row(t) - b.row(s)).cwiseAbs().sum() / k;
  return c;
}

// The example warped onto the reference's frames: per reference frame, the mean of the example frames the
// DTW path maps to it.
Eigen::MatrixXd WarpOnto(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& example) {
  const DtwResult r = Dtw(MeanAbsoluteCost(reference, example));
  Eigen::MatrixXd warped = Eigen::MatrixXd::Zero(reference.rows(), reference.cols());
  Eigen::VectorXd count = Eigen::VectorXd::Zero(reference.rows());
  for (const PathCell& cell : r.path) {
    warped.row(cell.a) += example.row(cell.b);
    count(cell.a) += 1;
  }
  for (Eigen::Index t = 0; t < warped.rows(); ++t) warped.row(t) /= count(t);  // Every row is on the path.
  return warped;
}

}  // namespace

Eigen::MatrixXd TemplateFeatureMatrix(const RelationalFeatures& features) {
  return features.strength.cwiseMax(0.0).cwiseMin(1.0);
}

void MotionTemplateOptions::Check() const {
  MOCAP_CHECK(iterations >= 1, "iterations must be >= 1, got " << iterations);
  MOCAP_CHECK(mask_spread >= 0 && mask_spread <= 1, "mask_spread must lie in [0, 1], got " << mask_spread);
}

double MotionTemplate::MaskedFraction() const {
  return weights.size() ? 1 - weights.sum() / static_cast<double>(weights.size()) : 0;
}

MotionTemplate LearnMotionTemplate(const std::vector<Eigen::MatrixXd>& examples, double frame_rate_hz,
                                   const MotionTemplateOptions& options) {
  options.Check();
  MOCAP_CHECK(!examples.empty(), "a motion template needs at least one example");
  for (std::size_t n = 0; n < examples.size(); ++n) {
    MOCAP_CHECK(examples[n].rows() > 0, "example " << n << " has no frames");
    MOCAP_CHECK(examples[n].cols() == examples[0].cols(), "example " << n << " has " << examples[n].cols()
                                                                     << " features, example 0 "
                                                                     << examples[0].cols());
    MOCAP_CHECK(examples[n].allFinite(), "example " << n << " holds a non-finite feature value");
  }
  std::vector<int> by_length(examples.size());
  std::iota(by_length.begin(), by_length.end(), 0);
  std::stable_sort(by_length.begin(), by_length.end(),
                   [&](int a, int b) { return examples[a].rows() < examples[b].rows(); });
  Eigen::MatrixXd reference = examples[by_length[examples.size() / 2]];
  MotionTemplate t;
  t.frame_rate_hz = frame_rate_hz;
  t.num_examples = static_cast<int>(examples.size());
  for (int round = 0; round < options.iterations; ++round) {
    std::vector<Eigen::MatrixXd> warped;
    Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(reference.rows(), reference.cols());
    for (const Eigen::MatrixXd& e : examples) {
      warped.push_back(WarpOnto(reference, e));
      mean += warped.back();
    }
    mean /= static_cast<double>(examples.size());
    Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(mean.rows(), mean.cols());
    for (const Eigen::MatrixXd& w : warped) spread += (w - mean).cwiseAbs();
    spread /= static_cast<double>(examples.size());
    t.values = mean;
    t.spread = spread;
    reference = mean;
  }
  t.weights = (t.spread.array() <= options.mask_spread).cast<double>();
  return t;
}

CostMatrix TemplateCostMatrix(const MotionTemplate& motion_template, const Eigen::MatrixXd& clip) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  MOCAP_CHECK(clip.cols() == motion_template.values.cols(),
              "the clip has " << clip.cols() << " features, the template " << motion_template.values.cols());
  // Row-major copies: the inner loop runs over one frame's features, contiguous (it vectorises).
  const RowMajor v = motion_template.values, w = motion_template.weights, y = clip;
  const int k = static_cast<int>(v.cols());
  CostMatrix c(v.rows(), y.rows());
  for (Eigen::Index t = 0; t < v.rows(); ++t) {
    const double total = w.row(t).sum();
    const double* vt = v.row(t).data();
    const double* wt = w.row(t).data();
    for (Eigen::Index s = 0; s < y.rows(); ++s) {
      const double* ys = y.row(s).data();
      double sum = 0;
      for (int i = 0; i < k; ++i) sum += wt[i] * std::abs(vt[i] - ys[i]);
      c(t, s) = total > 0 ? sum / total : 0;
    }
  }
  return c;
}

std::vector<TemplateMatch> SearchTemplate(const MotionTemplate& motion_template, const Eigen::MatrixXd& clip,
                                          int max_matches) {
  MOCAP_CHECK(clip.rows() > 0, "the clip has no frames");
  SubsequenceDtwOptions options;
  options.num_matches = max_matches > 0 ? max_matches : static_cast<int>(clip.rows());
  const SubsequenceDtwResult r = SubsequenceDtw(TemplateCostMatrix(motion_template, clip), options);
  std::vector<TemplateMatch> matches;
  for (const SubsequenceMatch& m : r.matches)
    matches.push_back({m.start, m.end, m.cost / motion_template.NumFrames()});
  return matches;
}

}  // namespace mocap
