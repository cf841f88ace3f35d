// `mocap bench retrieval`: the three ways to find a motion in a database, on HDM05's 188 clips
// ($MOCAP_TEST_DATA/motion/hdm05-cut-11, default ../shared/data) and on the same database repeated 10 times
// under random rotations about the vertical and floor translations (the relational features are computed
// again on each moved copy):
//   - index query (similarity/motion_index.h): each clip's whole-clip exact query over all 39 features,
//     median time per query, against the linear scan over frames that answers the same query;
//   - template search (similarity/motion_template.h): the squat template (learned from every squat) over
//     every clip, per database search;
//   - DTW search: subsequence DTW on d^q (the root excluded, so the moved copies' costs are the originals')
//     of the median-length squat over every clip, per database search.
// Without the data the stage reports that it skipped.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "bench/bench.h"
#include "core/io/motion_database.h"
#include "core/io/motion_file.h"
#include "core/stopwatch.h"
#include "similarity/cost_matrix.h"
#include "similarity/motion_index.h"
#include "similarity/motion_template.h"
#include "similarity/retrieval_index.h"
#include "similarity/subsequence_dtw.h"

namespace mocap::bench {
namespace {

struct Database {
  std::vector<PoseFeatures> poses;  // 30 Hz, for d^q.
  std::vector<RelationalFeatures> features;
  std::vector<bool> squat;
};

PoseFeatures MoveOnFloor(const PoseFeatures& f, double angle_rad, double dx_m, double dz_m) {
  PoseFeatures g = f;
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  g.x_m = (c * f.x_m + s * f.z_m).array() + dx_m;
  g.z_m = (-s * f.x_m + c * f.z_m).array() + dz_m;
  return g;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<BenchFigure> RunRetrievalBench(const BenchOptions& options) {
  const char* env = std::getenv("MOCAP_TEST_DATA");
  const std::string folder = std::string(env ? env : "../shared/data") + "/motion/hdm05-cut-11";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    return {{"retrieval: skipped", 0, 0, "", "", 0, "no " + folder + " (set MOCAP_TEST_DATA)"}};
  Database base;
  std::vector<PoseFeatures> full_rate;
  for (const MotionDatabaseEntry& e : ListMotionDatabase(folder)) {
    const MotionFile m = ReadMotionFile(e.path.string(), e.skeleton.string());
    full_rate.push_back(ComputePoseFeatures(m.model, m.motion));
    base.poses.push_back(SubsampleFrames(full_rate.back(), 4));
    base.features.push_back(ComputeRelationalFeatures(full_rate.back()));
    base.squat.push_back(e.relative.rfind("squat1Reps/", 0) == 0);
    if (options.quick && base.poses.size() >= 24) break;
  }
  // The template and the DTW query.
  std::vector<Eigen::MatrixXd> squats;
  std::vector<int> squat_clips;
  for (std::size_t c = 0; c < base.features.size(); ++c)
    if (base.squat[c])
      squats.push_back(TemplateFeatureMatrix(base.features[c])), squat_clips.push_back(static_cast<int>(c));
  if (squats.empty()) squats.push_back(TemplateFeatureMatrix(base.features[0])), squat_clips.push_back(0);
  const MotionTemplate squat_template = LearnMotionTemplate(squats, 30);
  std::stable_sort(squat_clips.begin(), squat_clips.end(),
                   [&](int a, int b) { return base.poses[a].NumFrames() < base.poses[b].NumFrames(); });
  const PoseFeatures& query = base.poses[squat_clips[squat_clips.size() / 2]];
  CostOptions dq;
  dq.measure = CostMeasure::kQuaternions;
  dq.joint_weights = Eigen::VectorXd::Ones(query.NumJoints());
  dq.joint_weights(0) = 0;  // The root: its world orientation differs on moved copies.
  dq.joint_weights /= dq.joint_weights.sum();

  std::vector<BenchFigure> figures;
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), shift(-5, 5);
  for (int copies : {1, 10}) {
    Database db;
    for (int k = 0; k < copies; ++k)
      for (std::size_t c = 0; c < full_rate.size(); ++c) {
        db.poses.push_back(base.poses[c]);
        db.features.push_back(k == 0 ? base.features[c]
                                     : ComputeRelationalFeatures(
                                           MoveOnFloor(full_rate[c], angle(rng), shift(rng), shift(rng))));
      }
    std::vector<std::vector<std::uint64_t>> vectors;
    std::vector<Eigen::MatrixXd> matrices;
    double frames = 0;
    for (const RelationalFeatures& f : db.features) {
      vectors.emplace_back(f.bits.begin(), f.bits.end());
      matrices.push_back(TemplateFeatureMatrix(f));
      frames += f.NumFrames();
    }
    const MotionIndex index(vectors);
    // Index queries: every original clip's whole-clip query; the linear scan on a sample of them.
    std::vector<double> index_s, scan_s;
    bool equal = true;
    for (std::size_t c = 0; c < base.features.size(); ++c) {
      const auto sets = QueryFromFrames(vectors[c]);
      std::vector<IndexHit> hits;
      index_s.push_back(BestTimeS([&] { hits = index.Query(sets); }, options.quick ? 1 : 3, 0));
      if (c % 8 == 0) {
        std::vector<IndexHit> scanned;
        scan_s.push_back(BestTimeS([&] { scanned = LinearScan(vectors, sets); }, 1, 0));
        equal = equal && scanned == hits;
      }
    }
    const double db_note = copies == 1 ? 1 : 10;
    figures.push_back({Format("index query, all 39 features (database x%.0f)", db_note),
                       Median(index_s),
                       static_cast<double>(index.NumSegments()),
                       "segments",
                       "linear scan over frames",
                       Median(scan_s),
                       Format("median of %.0f whole-clip queries; %.0f segments, %.0f frames",
                              base.features.size(), index.NumSegments(), frames) +
                           (equal ? "; hits equal the scan's" : "; HITS DIFFER FROM THE SCAN'S"),
                       {{"segments", static_cast<double>(index.NumSegments())},
                        {"stored_bytes", static_cast<double>(index.StoredBytes())}}});
    // Template search over the database.
    double template_cells = 0;
    for (const Eigen::MatrixXd& m : matrices)
      template_cells += static_cast<double>(m.rows()) * squat_template.NumFrames();
    const double template_s = BestTimeS(
        [&] {
          for (const Eigen::MatrixXd& m : matrices) SearchTemplate(squat_template, m);
        },
        1, 0);
    figures.push_back({Format("template search, squat (database x%.0f)", db_note), template_s, template_cells,
                       "cells", "", 0,
                       Format("%.0f template frames x %.0f database frames, all matches per clip",
                              squat_template.NumFrames(), frames)});
    // DTW search with d^q over the database.
    double dtw_cells = 0;
    for (const PoseFeatures& p : db.poses)
      dtw_cells += static_cast<double>(p.NumFrames()) * query.NumFrames();
    const double dtw_s = BestTimeS(
        [&] {
          for (const PoseFeatures& p : db.poses) SubsequenceDtw(ComputeCostMatrix(query, p, dq));
        },
        1, 0);
    figures.push_back({Format("subsequence DTW d^q, squat (database x%.0f)", db_note), dtw_s, dtw_cells,
                       "cells", "", 0,
                       Format("%.0f query frames x %.0f database frames at 30 Hz, %.0f joints",
                              query.NumFrames(), frames, query.NumJoints())});
  }
  return figures;
}

}  // namespace mocap::bench
