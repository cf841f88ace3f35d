// `mocap bench similarity`: fast d^p against its brute-force definition, d^q, DTW (full path, distance only,
// linear memory, multiscale) against plain loops, with this machine's measured GEMM rate and memory bandwidth
// as the limits the kernels are compared with.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "bench/bench.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/io/model_json.h"
#include "sim/procedural_motions.h"
#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"
#include "similarity/dtw_linear_memory.h"
#include "similarity/multiscale_dtw.h"
#include "similarity/pose_features.h"
#include "similarity/subsequence_dtw.h"

namespace mocap::bench {

namespace {

// Smooth random features: J joints wandering around a body-sized cloud, unit quaternions drifting.
PoseFeatures RandomFeatures(int frames, int joints, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  PoseFeatures f;
  for (int j = 0; j < joints; ++j) f.joint_names.push_back("j" + std::to_string(j));
  f.rotates.assign(joints, true);
  f.frame_rate_hz = 120;
  f.x_m.resize(frames, joints);
  f.y_m.resize(frames, joints);
  f.z_m.resize(frames, joints);
  f.rotations_wxyz.resize(frames, 4 * joints);
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(joints, 3) * 0.5;
  Eigen::MatrixXd q = Eigen::MatrixXd::Random(joints, 4);
  for (int i = 0; i < frames; ++i) {
    for (int j = 0; j < joints; ++j) {
      for (int c = 0; c < 3; ++c) p(j, c) += 0.01 * n(rng);
      for (int c = 0; c < 4; ++c) q(j, c) += 0.05 * n(rng);
      q.row(j).normalize();
      f.x_m(i, j) = p(j, 0) + 0.01 * i;
      f.y_m(i, j) = p(j, 1) + 1;
      f.z_m(i, j) = p(j, 2);
      for (int c = 0; c < 4; ++c) f.rotations_wxyz(i, 4 * j + c) = q(j, c);
    }
  }
  return f;
}

// The textbook DTW: the full accumulated-cost matrix, three-way min per cell (the same sums as dtw.h, so the
// same tie-break gives the same path), backtrack over it.
double PlainDtw(const CostMatrix& c, DtwPath* path) {
  const Eigen::Index m = c.rows(), n = c.cols();
  CostMatrix d(m, n);
  d(0, 0) = c(0, 0);
  for (Eigen::Index j = 1; j < n; ++j) d(0, j) = d(0, j - 1) + c(0, j);
  for (Eigen::Index i = 1; i < m; ++i) {
    d(i, 0) = d(i - 1, 0) + c(i, 0);
    for (Eigen::Index j = 1; j < n; ++j)
      d(i, j) = c(i, j) + std::min({d(i - 1, j - 1), d(i - 1, j), d(i, j - 1)});
  }
  path->clear();
  Eigen::Index i = m - 1, j = n - 1;
  path->push_back({static_cast<int>(i), static_cast<int>(j)});
  while (i > 0 || j > 0) {
    if (i == 0) {
      --j;
    } else if (j == 0) {
      --i;
    } else {
      const double diag = d(i - 1, j - 1) + c(i, j), up = d(i - 1, j) + c(i, j), left = d(i, j - 1) + c(i, j);
      if (diag <= up && diag <= left) {
        --i, --j;
      } else if (up <= left) {
        --i;
      } else {
        --j;
      }
    }
    path->push_back({static_cast<int>(i), static_cast<int>(j)});
  }
  std::reverse(path->begin(), path->end());
  return d(m - 1, n - 1);
}

// The textbook loop with step weights (full window): the three weighted sums, min, backtrack by the same
// rule.
double PlainWeightedDtw(const CostMatrix& c, const DtwStepWeights& w, DtwPath* path) {
  const Eigen::Index m = c.rows(), n = c.cols();
  CostMatrix d(m, n);
  d(0, 0) = c(0, 0);
  for (Eigen::Index j = 1; j < n; ++j) d(0, j) = d(0, j - 1) + w.horizontal * c(0, j);
  for (Eigen::Index i = 1; i < m; ++i) {
    d(i, 0) = d(i - 1, 0) + w.vertical * c(i, 0);
    for (Eigen::Index j = 1; j < n; ++j) {
      d(i, j) = std::min({d(i - 1, j - 1) + w.diagonal * c(i, j), d(i - 1, j) + w.vertical * c(i, j),
                          d(i, j - 1) + w.horizontal * c(i, j)});
    }
  }
  path->clear();
  Eigen::Index i = m - 1, j = n - 1;
  path->push_back({static_cast<int>(i), static_cast<int>(j)});
  constexpr double kInf = std::numeric_limits<double>::infinity();
  while (i > 0 || j > 0) {
    const double diag = i > 0 && j > 0 ? d(i - 1, j - 1) + w.diagonal * c(i, j) : kInf;
    const double up = i > 0 ? d(i - 1, j) + w.vertical * c(i, j) : kInf;
    const double left = j > 0 ? d(i, j - 1) + w.horizontal * c(i, j) : kInf;
    if (diag <= up && diag <= left) {
      --i, --j;
    } else if (up <= left) {
      --i;
    } else {
      --j;
    }
    path->push_back({static_cast<int>(i), static_cast<int>(j)});
  }
  std::reverse(path->begin(), path->end());
  return d(m - 1, n - 1);
}

// The textbook loop over a window's cells only (neighbours outside the window count as +inf), unit weights.
double PlainWindowDtw(const CostMatrix& c, const DtwWindow& window, DtwPath* path) {
  const int m = static_cast<int>(c.rows());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  CostMatrix d(c.rows(), c.cols());
  auto at = [&](int i, int j) {
    return i >= 0 && j >= window.first[i] && j <= window.last[i] ? d(i, j) : kInf;
  };
  for (int i = 0; i < m; ++i) {
    for (int j = window.first[i]; j <= window.last[i]; ++j)
      d(i, j) =
          i == 0 && j == 0 ? c(0, 0) : c(i, j) + std::min({at(i - 1, j - 1), at(i - 1, j), at(i, j - 1)});
  }
  path->clear();
  int i = m - 1, j = static_cast<int>(c.cols()) - 1;
  path->push_back({i, j});
  while (i > 0 || j > 0) {
    const double diag = at(i - 1, j - 1) + c(i, j), up = at(i - 1, j) + c(i, j),
                 left = at(i, j - 1) + c(i, j);
    if (diag <= up && diag <= left) {
      --i, --j;
    } else if (up <= left) {
      --i;
    } else {
      --j;
    }
    path->push_back({i, j});
  }
  std::reverse(path->begin(), path->end());
  return d(m - 1, c.cols() - 1);
}

// The textbook subsequence DTW (free start and end along the columns), unit weights: the full D matrix and
// its last row, the matching function.
Eigen::VectorXd PlainSubsequenceDtw(const CostMatrix& c) {
  const Eigen::Index m = c.rows(), n = c.cols();
  CostMatrix d(m, n);
  d.row(0) = c.row(0);
  for (Eigen::Index i = 1; i < m; ++i) {
    d(i, 0) = d(i - 1, 0) + c(i, 0);
    for (Eigen::Index j = 1; j < n; ++j)
      d(i, j) = c(i, j) + std::min({d(i - 1, j - 1), d(i - 1, j), d(i, j - 1)});
  }
  return d.row(m - 1).transpose();
}

}  // namespace

// Peak resident memory of the process since the last ResetPeakResidentBytes(), from /proc (0 if unknown).
std::int64_t PeakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return 0;
}
void ResetPeakResidentBytes() { std::ofstream("/proc/self/clear_refs") << "5"; }

// Two 10-minute walks at two speeds (72,000 frames each at 120 Hz) on the full-body model; d^q.
std::vector<BenchFigure> RunLongTakeBench() {
  constexpr int kFrames = 72000;
  constexpr double kRateHz = 120;
  const KinematicModel model = ReadModelJson((DataDir() / "models" / "fullbody.json").string());
  auto walk = [&](double cadence, double speed) {
    sim::WalkOptions w;
    w.cadence_steps_per_min = cadence;
    w.speed_m_s = speed;
    w.num_steps = static_cast<int>(std::ceil(kFrames / (kRateHz * 60 / cadence))) + 1;
    return SliceFrames(ComputePoseFeatures(model, sim::Walk(model, w, kRateHz)), 0, kFrames);
  };
  const PoseFeatures fast = walk(110, 1.3), slow = walk(90, 1.0);
  const double cells = static_cast<double>(kFrames) * kFrames;
  const std::string size = "72000x72000";
  constexpr std::int64_t kBudget = std::int64_t{2} << 30;
  std::vector<BenchFigure> figures;
  DtwResult exact[2];
  double seconds[2] = {0, 0};
  for (int threads = 1; threads <= 2; ++threads) {
    CostOptions options;
    options.parallel = threads > 1;
    LinearMemoryDtwOptions linear = LinearMemoryDtwOptionsForBudget(kFrames, kFrames, kBudget);
    linear.parallel = threads > 1;
    const auto cost = MakeLocalCost(fast, slow, options);
    LinearMemoryDtwSummary summary;
    ResetPeakResidentBytes();
    const auto start = std::chrono::steady_clock::now();
    exact[threads - 1] = DtwLinearMemory(*cost, {}, linear, &summary);
    seconds[threads - 1] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    figures.push_back(
        {"long takes: exact DTW path, d^q streamed, 2 GiB budget (" + std::to_string(threads) +
             (threads == 1 ? " thread) " : " threads) ") + size,
         seconds[threads - 1],
         cells,
         "cell",
         threads == 1 ? "" : "the same on 1 thread",
         threads == 1 ? 0 : seconds[0],
         Format("depth %.0f, %.3f cost evaluations per cell; ", summary.max_depth,
                summary.cost_cells_evaluated / cells) +
             Format("peak resident memory of the process %.2f GiB", PeakResidentBytes() / 1073741824.0),
         {{"peak_resident_bytes", static_cast<double>(PeakResidentBytes())}}});
  }
  CostOptions options;
  MultiscaleDtwSummary ms;
  DtwResult approx;
  const auto start = std::chrono::steady_clock::now();
  approx = MultiscaleDtw(fast, slow, options, {}, {}, &ms);
  const double s_ms = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const PathDeviation dev = ComparePaths(exact[1].path, approx.path, kFrames);
  figures.push_back(
      {"long takes: multiscale DTW path, d^q (2 threads) " + size, s_ms, cells, "cell",
       "exact path (2 threads)", seconds[1],
       Format("cost excess %.2e relative; path deviation mean %.3f max %.1f frames",
              approx.total_cost / exact[1].total_cost - 1, dev.mean_abs_frames, dev.max_abs_frames) +
           Format("; %.0f levels; the 1- and 2-thread exact paths are ", ms.levels) +
           (exact[0].path == exact[1].path ? "equal" : "NOT equal")});
  return figures;
}

std::vector<BenchFigure> RunSimilarityBench(const BenchOptions& bench_options) {
  std::vector<BenchFigure> figures;
  const bool quick = bench_options.quick;
  // Best of several runs; a quick run times each kernel once.
  auto timed = [&](const std::function<void()>& run, int min_runs, double min_seconds) {
    return quick ? BestTimeS(run, 1, 0) : BestTimeS(run, min_runs, min_seconds);
  };
  // Limits of this machine: a known GEMM (Eigen, double, one thread) and a streaming triad.
  double gemm_flops_per_s = 0;
  {
    const int kN = quick ? 200 : 1000;
    const Eigen::MatrixXd a = Eigen::MatrixXd::Random(kN, kN), b = Eigen::MatrixXd::Random(kN, kN);
    Eigen::MatrixXd c(kN, kN);
    const double s = timed([&] { c.noalias() = a * b; }, 3, 0.5);
    gemm_flops_per_s = 2.0 * kN * kN * kN / s;
    figures.push_back({"peak: Eigen GEMM " + std::to_string(kN) + "^3 (1 thread)", s, 2.0 * kN * kN * kN,
                       "flop", "", 0, "the practical double-precision flop limit of one core"});
  }
  double bytes_per_s = 0;
  {
    const Eigen::Index kN = quick ? 1 << 16 : 1 << 22;  // 3 x 32 MiB, beyond the caches (quick: in them).
    Eigen::VectorXd a = Eigen::VectorXd::Zero(kN), b = Eigen::VectorXd::Random(kN),
                    c = Eigen::VectorXd::Random(kN);
    const double s = timed([&] { a.noalias() = b + 0.5 * c; }, 5, 0.3);
    bytes_per_s = 3.0 * 8 * kN / s;
    figures.push_back({"peak: triad a = b + s c (1 thread)", s, 3.0 * 8 * kN, "B", "", 0,
                       "streaming memory bandwidth of one core"});
  }

  const int kFrames = bench_options.frames > 0 ? bench_options.frames : quick ? 200 : 2000;
  MOCAP_CHECK(kFrames >= 40, "bench: --frames must be >= 40, got " << kFrames);
  // The latency limit of a row-at-a-time DTW: one add and one min per cell on a serial dependency chain.
  double chain_cells_per_s = 0;
  {
    const int n = quick ? 1 << 12 : 1 << 16;
    const std::vector<double> c(n, 1e-9), y(n, 1e300);
    double x = 0;
    const double s = timed(
        [&] {
          for (int j = 0; j < n; ++j) {
            const double h = x + c[j];
            x = y[j] < h ? y[j] : h;
          }
        },
        20, 0.1);
    chain_cells_per_s = n / s;
    figures.push_back(
        {"peak: add+min dependency chain (1 thread)", s, static_cast<double>(n), "cell", "", 0,
         Format("latency of one DTW cell on a serial chain (%.2f ns; x = %.3g)", 1e9 * s / n, x)});
  }
  constexpr int kJoints = 31, kRho = 5;
  const std::string size = std::to_string(kFrames) + "x" + std::to_string(kFrames);
  const PoseFeatures fa = RandomFeatures(kFrames, kJoints, 1), fb = RandomFeatures(kFrames, kJoints, 2);
  const double cells = static_cast<double>(kFrames) * kFrames;

  // d^p: fast (1 and 2 threads) against the definition on a sub-block, scaled to the whole matrix.
  {
    CostOptions options;
    options.measure = CostMeasure::kPoints;
    options.points.window_radius = kRho;
    options.parallel = false;
    CostMatrix fast;
    const double s1 = timed([&] { fast = ComputeCostMatrix(fa, fb, options); }, 8, 1.0);
    const int kSubRows = std::min(20, kFrames / 4), kSubCols = std::min(500, kFrames / 2);
    const int kRow0 = kFrames / 2, kCol0 = kFrames / 3;
    CostMatrix slow;
    const double s_sub = timed(
        [&] {
          slow =
              ComputeCostBlockBruteForce(fa, fb, options, kRow0, kRow0 + kSubRows, kCol0, kCol0 + kSubCols);
        },
        2, 0.3);
    const double s_ref = s_sub * cells / (kSubRows * kSubCols);
    const double err = ((fast.block(kRow0, kCol0, kSubRows, kSubCols) - slow).cwiseAbs().array() /
                        slow.cwiseAbs().array().max(1e-3 * slow.maxCoeff()))
                           .maxCoeff();
    // GEMM work per cell: 3 products of inner size 2J, 2J and J (2 flops per multiply-add).
    const double gemm_flops = cells * (4.0 * kJoints + 4.0 * kJoints + 2.0 * kJoints);
    figures.push_back(
        {"d^p fast, J=31 rho=5 " + size + " (1 thread)", s1, cells, "cell", "brute force (definition)", s_ref,
         Format("brute force timed on a %.0fx%.0f sub-block and scaled; max relative difference %.1e; ",
                kSubRows, kSubCols, err) +
             Format("GEMM flops alone %.2f Gflop/s = %.0f%% of the GEMM peak", gemm_flops / s1 / 1e9,
                    100 * gemm_flops / s1 / gemm_flops_per_s)});
    options.parallel = true;
    const double s2 = timed([&] { fast = ComputeCostMatrix(fa, fb, options); }, 8, 1.0);
    figures.push_back({"d^p fast, " + size + " (2 threads)", s2, cells, "cell", "d^p fast (1 thread)", s1,
                       "ratio = parallel speed-up over row blocks"});
  }
  // d^q: blocked kernel (1 and 2 threads) against the definition on a sub-block.
  {
    CostOptions options;
    options.measure = CostMeasure::kQuaternions;
    options.parallel = false;
    CostMatrix fast;
    const double s1 = timed([&] { fast = ComputeCostMatrix(fa, fb, options); }, 8, 1.0);
    const int kSubRows = std::min(100, kFrames / 2), kSubCols = kFrames;
    CostMatrix slow;
    const double s_sub =
        timed([&] { slow = ComputeCostBlockBruteForce(fa, fb, options, 0, kSubRows, 0, kSubCols); }, 2, 0.3);
    const double s_ref = s_sub * cells / (kSubRows * kSubCols);
    const double err = (fast.topRows(kSubRows) - slow).cwiseAbs().maxCoeff();
    const double flops = cells * (kJoints - 1) * 9.0;  // Root excluded; 9 flops per joint and cell.
    figures.push_back({"d^q blocked, J=31 " + size + " (1 thread)", s1, cells, "cell",
                       "plain loop (definition)", s_ref,
                       Format("%.2f Gflop/s = %.0f%% of the GEMM peak; ", flops / s1 / 1e9,
                              100 * flops / s1 / gemm_flops_per_s) +
                           Format("reference timed on %.0fx%.0f and scaled; max difference %.1e", kSubRows,
                                  kSubCols, err)});
    options.parallel = true;
    const double s2 = timed([&] { fast = ComputeCostMatrix(fa, fb, options); }, 8, 1.0);
    figures.push_back({"d^q blocked, " + size + " (2 threads)", s2, cells, "cell", "d^q blocked (1 thread)",
                       s1, "ratio = parallel speed-up over row blocks"});
  }
  // DTW on the d^q matrix of the two motions. Limits: a row-at-a-time loop waits for one add + min per cell
  // (the chain above); the strip kernel has four such chains in flight; every cell reads 8 bytes of cost
  // (plus 1/4 byte of directions for the full path).
  {
    CostOptions options;
    const CostMatrix c = ComputeCostMatrix(fa, fb, options);
    auto limits = [&](double seconds, double bytes_per_cell) {
      return Format("; %.0f%% of the latency limit of 4 chains (%.2e cells/s), ",
                    100 * cells / seconds / (4 * chain_cells_per_s), 4 * chain_cells_per_s) +
             Format("%.0f%% of the byte limit (%.2f B/cell streamed: %.2e cells/s)",
                    100 * cells / seconds / (bytes_per_s / bytes_per_cell), bytes_per_cell,
                    bytes_per_s / bytes_per_cell);
    };
    DtwPath plain_path;
    double plain_cost = 0;
    const double s_plain = timed([&] { plain_cost = PlainDtw(c, &plain_path); }, 8, 0.5);
    figures.push_back(
        {"DTW plain textbook loop " + size, s_plain, cells, "cell", "", 0,
         "the reference: d = c + min(3 neighbours) over a full D matrix, then its backtrack" +
             Format("; %.0f%% of the one-chain latency limit", 100 * cells / s_plain / chain_cells_per_s)});
    DtwResult full;
    const double s_full = timed([&] { full = Dtw(c); }, 8, 0.5);
    figures.push_back({"DTW full path " + size, s_full, cells, "cell", "plain loop, full D matrix", s_plain,
                       std::string("same path as the plain loop: ") +
                           (full.path == plain_path ? "yes" : "NO") +
                           Format("; cost difference %.1e", std::abs(full.total_cost - plain_cost)) +
                           limits(s_full, 8.25)});
    DtwDistanceResult distance;
    const double s_dist = timed([&] { distance = DtwDistance(c); }, 8, 0.5);
    figures.push_back(
        {"DTW distance only (two rows) " + size, s_dist, cells, "cell", "plain loop, full D matrix", s_plain,
         Format("cost difference %.1e", std::abs(distance.total_cost - plain_cost)) + limits(s_dist, 8)});
    // Step weights (the symmetric pattern): a multiply-add per step on the chain.
    const DtwStepWeights symmetric{1, 1, 2};
    DtwOptions weighted;
    weighted.step_weights = symmetric;
    DtwPath plain_weighted_path;
    double plain_weighted_cost = 0;
    const double s_plain_w =
        timed([&] { plain_weighted_cost = PlainWeightedDtw(c, symmetric, &plain_weighted_path); }, 8, 0.5);
    DtwResult full_w;
    const double s_full_w = timed([&] { full_w = Dtw(c, weighted); }, 8, 0.5);
    figures.push_back(
        {"DTW full path, step weights 1,1,2 " + size, s_full_w, cells, "cell",
         "plain weighted loop, full D matrix", s_plain_w,
         std::string("same path: ") + (full_w.path == plain_weighted_path ? "yes" : "NO") +
             Format("; cost difference %.1e", std::abs(full_w.total_cost - plain_weighted_cost))});
    DtwDistanceResult distance_w;
    const double s_dist_w = timed([&] { distance_w = DtwDistance(c, weighted); }, 8, 0.5);
    figures.push_back(
        {"DTW distance only, step weights 1,1,2 " + size, s_dist_w, cells, "cell",
         "plain weighted loop, full D matrix", s_plain_w,
         Format("cost difference %.1e", std::abs(distance_w.total_cost - plain_weighted_cost))});
    // A Sakoe-Chiba band of radius frames / 20: rates per window cell.
    DtwOptions banded;
    banded.constraint = DtwConstraint::kSakoeChibaBand;
    banded.band_radius = kFrames / 20;
    const DtwWindow window = MakeDtwWindow(kFrames, kFrames, banded);
    const double band_cells = static_cast<double>(window.NumCells());
    DtwPath plain_band_path;
    double plain_band_cost = 0;
    const double s_plain_b =
        timed([&] { plain_band_cost = PlainWindowDtw(c, window, &plain_band_path); }, 8, 0.5);
    DtwResult full_b;
    const double s_full_b = timed([&] { full_b = Dtw(c, banded); }, 8, 0.5);
    figures.push_back({Format("DTW full path, band radius %.0f ", banded.band_radius) + size, s_full_b,
                       band_cells, "cell", "plain loop over the band's cells", s_plain_b,
                       std::string("same path: ") + (full_b.path == plain_band_path ? "yes" : "NO") +
                           Format("; cost difference %.1e; ", std::abs(full_b.total_cost - plain_band_cost)) +
                           Format("rate per window cell (%.0f of the %.0f cells)", band_cells, cells)});
    DtwDistanceResult distance_b;
    const double s_dist_b = timed([&] { distance_b = DtwDistance(c, banded); }, 8, 0.5);
    figures.push_back({Format("DTW distance only, band radius %.0f ", banded.band_radius) + size, s_dist_b,
                       band_cells, "cell", "plain loop over the band's cells", s_plain_b,
                       Format("cost difference %.1e", std::abs(distance_b.total_cost - plain_band_cost))});
    // Subsequence DTW: a tenth of A's frames as the query, searched in all of B (one match).
    {
      const CostMatrix query_by_take = c.middleRows(kFrames / 4, kFrames / 10);
      const double sub_cells = static_cast<double>(query_by_take.size());
      Eigen::VectorXd plain_delta;
      const double s_plain_sub = timed([&] { plain_delta = PlainSubsequenceDtw(query_by_take); }, 8, 0.3);
      SubsequenceDtwResult sub;
      const double s_sub = timed([&] { sub = SubsequenceDtw(query_by_take); }, 8, 0.3);
      figures.push_back(
          {"subsequence DTW " + std::to_string(kFrames / 10) + "x" + std::to_string(kFrames), s_sub,
           sub_cells, "cell", "plain loop, full D matrix", s_plain_sub,
           std::string("same matching function: ") + (sub.matching_function == plain_delta ? "yes" : "NO") +
               "; includes the sort of the matching function and the backtrack of the best match"});
    }
    DtwResult linear;
    LinearMemoryDtwSummary summary;
    const auto matrix_cost = MakeMatrixCost(c);
    const double s_lin = timed([&] { linear = DtwLinearMemory(*matrix_cost, {}, {}, &summary); }, 2, 0.3);
    figures.push_back(
        {"DTW linear memory (stored costs) " + size, s_lin, cells, "cell", "DTW full path", s_full,
         std::string("path equal to the full path: ") + (linear.path == full.path ? "yes" : "NO") +
             Format("; %.2f cost evaluations per cell", summary.cost_cells_evaluated / cells)});
    // Linear memory with d^q computed on demand (no matrix at all), against matrix + full DTW.
    const auto on_demand = MakeLocalCost(fa, fb, options);
    CostOptions serial = options;
    serial.parallel = false;
    const double s_matrix_dtw = timed([&] { full = Dtw(ComputeCostMatrix(fa, fb, serial)); }, 2, 0.3);
    const double s_lin_q = timed([&] { linear = DtwLinearMemory(*on_demand, {}, {}, &summary); }, 2, 0.3);
    figures.push_back({"DTW linear memory, d^q on demand " + size, s_lin_q, cells, "cell",
                       "d^q matrix + full DTW (1 thread)", s_matrix_dtw,
                       std::string("path equal: ") + (linear.path == full.path ? "yes" : "NO") +
                           Format("; %.2f d^q evaluations per cell", summary.cost_cells_evaluated / cells)});
    // The streamed path (one pass: the base case holds every cell's directions, costs by chunks of rows) is
    // what mocap compare runs: against the plain loop on stored costs, and against the d^q matrix + the plain
    // loop, the way every comparison was done before (1 thread each, then 2 threads).
    {
      LinearMemoryDtwOptions one_pass =
          LinearMemoryDtwOptionsForBudget(kFrames, kFrames, std::int64_t{1} << 30);
      one_pass.parallel = false;
      DtwResult streamed;
      LinearMemoryDtwSummary streamed_summary;
      const double s_stream =
          timed([&] { streamed = DtwLinearMemory(*matrix_cost, {}, one_pass, &streamed_summary); }, 4, 0.3);
      figures.push_back({"DTW linear memory streamed, one pass (stored costs) " + size, s_stream, cells,
                         "cell", "plain loop, full D matrix", s_plain,
                         std::string("path equal to the full path: ") +
                             (streamed.path == full.path ? "yes" : "NO") +
                             Format("; depth %.0f, %.3f cost fetches per cell", streamed_summary.max_depth,
                                    streamed_summary.cost_cells_evaluated / cells)});
      DtwPath matrix_plain_path;
      const double s_matrix_plain =
          timed([&] { PlainDtw(ComputeCostMatrix(fa, fb, serial), &matrix_plain_path); }, 2, 0.3);
      const double s_stream_q =
          timed([&] { streamed = DtwLinearMemory(*on_demand, {}, one_pass, &streamed_summary); }, 2, 0.3);
      figures.push_back({"DTW linear memory streamed, d^q on demand (1 thread) " + size, s_stream_q, cells,
                         "cell", "d^q matrix + plain loop (1 thread)", s_matrix_plain,
                         std::string("path equal to the plain loop's: ") +
                             (streamed.path == matrix_plain_path ? "yes" : "NO")});
      one_pass.parallel = true;
      const auto on_demand_parallel = MakeLocalCost(fa, fb, options);
      const double s_stream_q2 = timed(
          [&] { streamed = DtwLinearMemory(*on_demand_parallel, {}, one_pass, &streamed_summary); }, 2, 0.3);
      figures.push_back({"DTW linear memory streamed, d^q on demand (all threads) " + size, s_stream_q2,
                         cells, "cell", "the same on 1 thread", s_stream_q,
                         "costs of each 128-row chunk in 32-row blocks on all cores, computed while the "
                         "previous chunk is swept"});
    }
    // Multiscale: on a pair with a real correspondence (B a time-warped copy of A's features).
    std::vector<int> take;
    for (double t = 0; t < kFrames - 1; t += 0.8 + 0.4 * std::sin(take.size() * 0.01))
      take.push_back(static_cast<int>(t));
    PoseFeatures warped = fa;
    warped.x_m.resize(take.size(), kJoints);
    warped.y_m.resize(take.size(), kJoints);
    warped.z_m.resize(take.size(), kJoints);
    warped.rotations_wxyz.resize(take.size(), 4 * kJoints);
    for (std::size_t k = 0; k < take.size(); ++k) {
      warped.x_m.row(k) = fa.x_m.row(take[k]);
      warped.y_m.row(k) = fa.y_m.row(take[k]);
      warped.z_m.row(k) = fa.z_m.row(take[k]);
      warped.rotations_wxyz.row(k) = fa.rotations_wxyz.row(take[k]);
    }
    const double pair_cells = static_cast<double>(kFrames) * take.size();
    DtwResult exact;
    const double s_exact = timed([&] { exact = Dtw(ComputeCostMatrix(fa, warped, serial)); }, 2, 0.3);
    MultiscaleDtwSummary ms;
    DtwResult approx;
    const double s_ms = timed([&] { approx = MultiscaleDtw(fa, warped, serial, {}, {}, &ms); }, 2, 0.3);
    const PathDeviation dev = ComparePaths(exact.path, approx.path, kFrames);
    figures.push_back(
        {"DTW multiscale, d^q " + std::to_string(kFrames) + "x" + std::to_string(take.size()), s_ms,
         pair_cells, "cell", "d^q matrix + full DTW (1 thread)", s_exact,
         Format("cost excess %.2e relative; path deviation mean %.3f max %.1f frames; ",
                approx.total_cost / exact.total_cost - 1, dev.mean_abs_frames, dev.max_abs_frames) +
             Format("%.0f levels, %.3f of the cells evaluated", ms.levels, ms.cells_evaluated / pair_cells)});
  }
  if (bench_options.long_takes && !quick) {
    std::vector<BenchFigure> long_figures = RunLongTakeBench();
    figures.insert(figures.end(), long_figures.begin(), long_figures.end());
  }
  return figures;
}

}  // namespace mocap::bench
