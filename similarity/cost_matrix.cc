#include "similarity/cost_matrix.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parallel.h"
#include "similarity/joint_weights.h"

namespace mocap {

const char* CostMeasureName(CostMeasure measure) {
  return measure == CostMeasure::kPoints ? "points" : "quat";
}

void CostOptions::Check() const {
  points.Check();
  MOCAP_CHECK(block_rows >= 1, "block_rows must be positive, got " << block_rows);
  if (joint_weights.size() > 0)
    NormalizeJointWeights(joint_weights);  // Throws on negative or zero-sum weights.
}

namespace {

Eigen::VectorXd EffectiveJointWeights(const PoseFeatures& a, const CostOptions& options) {
  if (options.joint_weights.size() == 0) return UniformJointWeights(a.NumJoints());
  MOCAP_CHECK(options.joint_weights.size() == a.NumJoints(),
              options.joint_weights.size() << " joint weights for " << a.NumJoints() << " joints");
  return NormalizeJointWeights(options.joint_weights);
}

void CheckInputs(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& options) {
  options.Check();
  MOCAP_CHECK(a.NumFrames() > 0 && b.NumFrames() > 0,
              "empty motion: A has " << a.NumFrames() << " frames, B has " << b.NumFrames());
  CheckSameJoints(a, b);
}

// One motion's padded, centred planar terms for fast d^p (see cost_matrix.h).
struct PreparedCloud {
  int frames = 0;
  Eigen::MatrixXd xz, xz_weighted, zx_negated, y, y_weighted;  // (frames + 2 rho) x (2J or J).
  Eigen::VectorXd self_xz, self_y, xbar, zbar;                 // Window sums per (unpadded) frame.
};

PreparedCloud PrepareCloud(const PoseFeatures& f, const Eigen::VectorXd& w, int rho) {
  PreparedCloud p;
  p.frames = f.NumFrames();
  const int joints = f.NumJoints(), padded = p.frames + 2 * rho;
  const double x_mean = f.x_m.mean(), z_mean = f.z_m.mean();
  p.xz.resize(padded, 2 * joints);
  p.y.resize(padded, joints);
  for (int r = 0; r < padded; ++r) {
    const int frame = std::clamp(r - rho, 0, p.frames - 1);
    p.xz.row(r).head(joints) = f.x_m.row(frame).array() - x_mean;
    p.xz.row(r).tail(joints) = f.z_m.row(frame).array() - z_mean;
    p.y.row(r) = f.y_m.row(frame);
  }
  p.zx_negated.resize(padded, 2 * joints);
  p.zx_negated.leftCols(joints) = p.xz.rightCols(joints);
  p.zx_negated.rightCols(joints) = -p.xz.leftCols(joints);
  const Eigen::RowVectorXd w_row = w.transpose();
  p.xz_weighted = p.xz;
  p.xz_weighted.leftCols(joints).array().rowwise() *= w_row.array();
  p.xz_weighted.rightCols(joints).array().rowwise() *= w_row.array();
  p.y_weighted = p.y.array().rowwise() * w_row.array();
  // Per padded frame, then window sums by direct summation (exact enough and only O(frames rho)).
  const Eigen::VectorXd sxz = (p.xz_weighted.array() * p.xz.array()).rowwise().sum();
  const Eigen::VectorXd sy = (p.y_weighted.array() * p.y.array()).rowwise().sum();
  const Eigen::VectorXd sx = p.xz_weighted.leftCols(joints).rowwise().sum();
  const Eigen::VectorXd sz = p.xz_weighted.rightCols(joints).rowwise().sum();
  p.self_xz.resize(p.frames);
  p.self_y.resize(p.frames);
  p.xbar.resize(p.frames);
  p.zbar.resize(p.frames);
  for (int m = 0; m < p.frames; ++m) {
    p.self_xz[m] = sxz.segment(m, 2 * rho + 1).sum();
    p.self_y[m] = sy.segment(m, 2 * rho + 1).sum();
    p.xbar[m] = sx.segment(m, 2 * rho + 1).sum();
    p.zbar[m] = sz.segment(m, 2 * rho + 1).sum();
  }
  return p;
}

// Turns G into running sums along its diagonals: G(r, k) += G(r - 1, k - 1).
void DiagonalRunningSums(CostMatrix& g) {
  for (Eigen::Index r = 1; r < g.rows(); ++r) {
    const double* __restrict above = g.row(r - 1).data();
    double* __restrict row = g.row(r).data();
    for (Eigen::Index k = 1; k < g.cols(); ++k) row[k] += above[k - 1];
  }
}

class PointCloudCost : public LocalCost {
 public:
  PointCloudCost(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& options)
      : options_(options.points), rho_(options.points.window_radius) {
    const Eigen::VectorXd w = EffectiveJointWeights(a, options);
    a_ = PrepareCloud(a, w, rho_);
    b_ = PrepareCloud(b, w, rho_);
    window_weight_ = (2 * rho_ + 1) * w.sum();
  }
  int Rows() const override { return a_.frames; }
  int Cols() const override { return b_.frames; }

  void Block(int i0, int i1, int j0, int j1, double* out, Eigen::Index stride) const override {
    MOCAP_CHECK(0 <= i0 && i0 <= i1 && i1 <= Rows() && 0 <= j0 && j0 <= j1 && j1 <= Cols(),
                "block out of range");
    if (i0 == i1 || j0 == j1) return;
    const int span = 2 * rho_, rows = i1 - i0 + span, cols = j1 - j0 + span, width = j1 - j0;
    // G with a zero first row and column, so that after the diagonal running sums the window (r..r+span,
    // k..k+span) of the products is G(r + span + 1, k + span + 1) - G(r, k), with no edge cases.
    CostMatrix g1 = CostMatrix::Zero(rows + 1, cols + 1), g2 = CostMatrix::Zero(rows + 1, cols + 1),
               g3 = CostMatrix::Zero(rows + 1, cols + 1);
    const auto lhs_xz = a_.xz_weighted.middleRows(i0, rows);
    g1.bottomRightCorner(rows, cols).noalias() = lhs_xz * b_.xz.middleRows(j0, cols).transpose();
    g2.bottomRightCorner(rows, cols).noalias() = lhs_xz * b_.zx_negated.middleRows(j0, cols).transpose();
    g3.bottomRightCorner(rows, cols).noalias() =
        a_.y_weighted.middleRows(i0, rows) * b_.y.middleRows(j0, cols).transpose();
    DiagonalRunningSums(g1);
    DiagonalRunningSums(g2);
    DiagonalRunningSums(g3);
    const double inv_w = 1 / window_weight_;
    const auto xb = b_.xbar.segment(j0, width).array(), zb = b_.zbar.segment(j0, width).array();
    const Eigen::ArrayXd self_b = b_.self_y.segment(j0, width).array() +
                                  b_.self_xz.segment(j0, width).array() - (xb * xb + zb * zb) * inv_w;
    Eigen::ArrayXd s1(width), s2(width), s3(width), big_a(width), big_b(width);
    for (int m = i0; m < i1; ++m) {
      const int r = m - i0;
      const double xa = a_.xbar[m], za = a_.zbar[m];
      const double self_a = a_.self_y[m] + a_.self_xz[m] - (xa * xa + za * za) * inv_w;
      s1 = g1.row(r + span + 1).segment(span + 1, width).array() - g1.row(r).head(width).array();
      s2 = g2.row(r + span + 1).segment(span + 1, width).array() - g2.row(r).head(width).array();
      s3 = g3.row(r + span + 1).segment(span + 1, width).array() - g3.row(r).head(width).array();
      big_a = s1 - (xa * xb + za * zb) * inv_w;
      big_b = s2 - (xa * zb - xb * za) * inv_w;
      Eigen::Map<Eigen::ArrayXd> row_out(out + static_cast<Eigen::Index>(r) * stride, width);
      row_out = (self_a + self_b - 2 * s3 - 2 * (big_a.square() + big_b.square()).sqrt()).max(0.0);
      if (options_.divide_by_window_size) row_out /= 2 * rho_ + 1;
      if (options_.square_root) row_out = row_out.sqrt();
    }
  }

 private:
  PointCloudDistanceOptions options_;
  int rho_;
  PreparedCloud a_, b_;
  double window_weight_ = 1;
};

class QuaternionCost : public LocalCost {
 public:
  QuaternionCost(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& options)
      : a_(a),
        b_(b),
        options_(options.quaternions),
        weights_(QuaternionDistanceWeights(a, EffectiveJointWeights(a, options), options.quaternions)) {}
  int Rows() const override { return a_.NumFrames(); }
  int Cols() const override { return b_.NumFrames(); }
  void Block(int i0, int i1, int j0, int j1, double* out, Eigen::Index stride) const override {
    QuaternionDistanceBlock(a_, b_, weights_, options_, i0, i1, j0, j1, out, stride);
  }

 private:
  const PoseFeatures& a_;
  const PoseFeatures& b_;
  QuaternionDistanceOptions options_;
  Eigen::VectorXd weights_;
};

class MatrixCost : public LocalCost {
 public:
  explicit MatrixCost(const CostMatrix& matrix) : matrix_(matrix) {}
  int Rows() const override { return static_cast<int>(matrix_.rows()); }
  int Cols() const override { return static_cast<int>(matrix_.cols()); }
  void Block(int i0, int i1, int j0, int j1, double* out, Eigen::Index stride) const override {
    MOCAP_CHECK(0 <= i0 && i0 <= i1 && i1 <= Rows() && 0 <= j0 && j0 <= j1 && j1 <= Cols(),
                "block out of range");
    for (int i = i0; i < i1; ++i) {
      std::copy(matrix_.row(i).data() + j0, matrix_.row(i).data() + j1, out + (i - i0) * stride);
    }
  }

 private:
  const CostMatrix& matrix_;
};

template <typename Body>
void ForEachRowBlock(int rows, const CostOptions& options, Body body) {
  const int blocks = (rows + options.block_rows - 1) / options.block_rows;
  auto run = [&](int block) {
    const int i0 = block * options.block_rows;
    body(i0, std::min(rows, i0 + options.block_rows));
  };
  if (options.parallel) {
    ParallelFor(0, blocks, run);
  } else {
    for (int block = 0; block < blocks; ++block) run(block);
  }
}

}  // namespace

std::unique_ptr<LocalCost> MakeLocalCost(const PoseFeatures& a, const PoseFeatures& b,
                                         const CostOptions& options) {
  CheckInputs(a, b, options);
  if (options.measure == CostMeasure::kPoints) return std::make_unique<PointCloudCost>(a, b, options);
  return std::make_unique<QuaternionCost>(a, b, options);
}

std::unique_ptr<LocalCost> MakeMatrixCost(const CostMatrix& matrix) {
  return std::make_unique<MatrixCost>(matrix);
}

CostMatrix ComputeCostMatrix(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& options) {
  const std::unique_ptr<LocalCost> cost = MakeLocalCost(a, b, options);
  CostMatrix c(a.NumFrames(), b.NumFrames());
  ForEachRowBlock(a.NumFrames(), options,
                  [&](int i0, int i1) { cost->Block(i0, i1, 0, b.NumFrames(), c.row(i0).data(), c.cols()); });
  return c;
}

CostMatrix ComputeSelfSimilarityMatrix(const PoseFeatures& a, const CostOptions& options) {
  const std::unique_ptr<LocalCost> cost = MakeLocalCost(a, a, options);
  const int n = a.NumFrames();
  CostMatrix c(n, n);
  ForEachRowBlock(n, options,
                  [&](int i0, int i1) { cost->Block(i0, i1, i0, n, c.row(i0).data() + i0, c.cols()); });
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < i; ++j) c(i, j) = c(j, i);
  }
  return c;
}

CostMatrix ComputeCostBlockBruteForce(const PoseFeatures& a, const PoseFeatures& b,
                                      const CostOptions& options, int i0, int i1, int j0, int j1) {
  CheckInputs(a, b, options);
  MOCAP_CHECK(0 <= i0 && i0 <= i1 && i1 <= a.NumFrames() && 0 <= j0 && j0 <= j1 && j1 <= b.NumFrames(),
              "block out of range");
  const Eigen::VectorXd w = EffectiveJointWeights(a, options);
  const Eigen::VectorXd wq = QuaternionDistanceWeights(a, w, options.quaternions);
  CostMatrix c(i1 - i0, j1 - j0);
  for (int m = i0; m < i1; ++m) {
    for (int n = j0; n < j1; ++n) {
      c(m - i0, n - j0) = options.measure == CostMeasure::kPoints
                              ? PointCloudDistance(a, m, b, n, w, options.points)
                              : QuaternionDistance(a, m, b, n, wq, options.quaternions);
    }
  }
  return c;
}

CostMatrix ComputeCostMatrixBruteForce(const PoseFeatures& a, const PoseFeatures& b,
                                       const CostOptions& options) {
  return ComputeCostBlockBruteForce(a, b, options, 0, a.NumFrames(), 0, b.NumFrames());
}

}  // namespace mocap
