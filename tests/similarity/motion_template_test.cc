// Motion templates: learning from examples (identical, time-warped, disagreeing), the masked search, and the
// leave-one-actor-out retrieval of HDM05's 11 classes (templates learned on two actors, searched on the third)
// against DTW on d^q (1-nearest-neighbour and subsequence search with the same queries).
#include "similarity/motion_template.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "core/io/motion_database.h"
#include "core/io/motion_file.h"
#include "core/stopwatch.h"
#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"
#include "similarity/subsequence_dtw.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// A smooth random feature matrix: frames x 39, values in [0, 1].
Eigen::MatrixXd RandomClip(std::mt19937& rng, int frames) {
  std::uniform_real_distribution<double> phase(0, 6.28), speed(0.05, 0.3);
  Eigen::MatrixXd m(frames, 39);
  for (int i = 0; i < 39; ++i) {
    const double p = phase(rng), w = speed(rng);
    for (int t = 0; t < frames; ++t) m(t, i) = 0.5 + 0.5 * std::sin(p + w * t);
  }
  return m.array().round();  // Boolean-like, as most strengths are.
}

// The clip resampled at times tau(k) (nearest frame): a time warp.
Eigen::MatrixXd Warp(const Eigen::MatrixXd& clip, double speed_from, double speed_to) {
  std::vector<int> frames;
  double t = 0;
  const int n = static_cast<int>(clip.rows());
  while (t <= n - 1) {
    frames.push_back(static_cast<int>(std::lround(t)));
    t += speed_from + (speed_to - speed_from) * t / (n - 1);
  }
  Eigen::MatrixXd out(frames.size(), clip.cols());
  for (std::size_t k = 0; k < frames.size(); ++k) out.row(k) = clip.row(frames[k]);
  return out;
}

TEST(MotionTemplate, IdenticalExamplesGiveTheExampleUnmasked) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd clip = RandomClip(rng, 60);
  const MotionTemplate t = LearnMotionTemplate({clip, clip, clip}, 30);
  EXPECT_EQ(t.NumFrames(), 60);
  EXPECT_LT((t.values - clip).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(t.MaskedFraction(), 0);
  EXPECT_EQ(t.num_examples, 3);
}

TEST(MotionTemplate, TimeWarpedExamplesAlignOntoTheReference) {
  // Copies of one clip played at varying speeds (0.7x to 1.4x): aligned by DTW, they agree everywhere but at
  // the switching frames, where a warp's rounding can move an edge by one frame.
  std::mt19937 rng(2);
  const Eigen::MatrixXd clip = RandomClip(rng, 90);
  const std::vector<Eigen::MatrixXd> examples = {Warp(clip, 0.7, 1.4), clip, Warp(clip, 1.3, 0.8),
                                                 Warp(clip, 0.9, 1.1), Warp(clip, 1.2, 1.2)};
  const MotionTemplate t = LearnMotionTemplate(examples, 30);
  EXPECT_LT(t.MaskedFraction(), 0.05);
  // Unrelated clips do not align: most of their template is masked.
  std::vector<Eigen::MatrixXd> unrelated;
  for (int n = 0; n < 5; ++n) unrelated.push_back(RandomClip(rng, 90));
  EXPECT_GT(LearnMotionTemplate(unrelated, 30).MaskedFraction(), 0.3);
}

TEST(MotionTemplate, FeaturesTheExamplesDisagreeOnAreMasked) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd clip = RandomClip(rng, 50);
  std::vector<Eigen::MatrixXd> examples(6, clip);
  for (int n = 0; n < 6; ++n) examples[n].col(5).setConstant(n % 2);  // Feature 6: half on, half off.
  const MotionTemplate t = LearnMotionTemplate(examples, 30);
  EXPECT_EQ(t.weights.col(5).sum(), 0) << "the disputed feature is masked in every frame";
  EXPECT_NEAR(t.MaskedFraction(), 1.0 / 39, 1e-12);
}

TEST(MotionTemplate, SearchFindsAnInstanceInsideALongerClip) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd instance = RandomClip(rng, 40);
  const MotionTemplate t = LearnMotionTemplate({instance, Warp(instance, 0.8, 1.2)}, 30);
  Eigen::MatrixXd clip(200, 39);
  clip.topRows(70) = RandomClip(rng, 70);
  const Eigen::MatrixXd slow = Warp(instance, 0.75, 0.75);  // 1.33x slower: 53 frames.
  clip.middleRows(70, slow.rows()) = slow;
  clip.bottomRows(200 - 70 - slow.rows()) = RandomClip(rng, 200 - 70 - static_cast<int>(slow.rows()));
  const std::vector<TemplateMatch> matches = SearchTemplate(t, clip);
  ASSERT_FALSE(matches.empty());
  EXPECT_NEAR(matches[0].first_frame, 70, 2);
  EXPECT_NEAR(matches[0].last_frame, 70 + slow.rows() - 1, 2);
  EXPECT_LT(matches[0].cost, 0.05);
  for (std::size_t k = 1; k < matches.size(); ++k) EXPECT_GE(matches[k].cost, matches[k - 1].cost);
}

TEST(MotionTemplate, BadExamplesAreRejected) {
  EXPECT_THROW(LearnMotionTemplate({}, 30), std::invalid_argument);
  EXPECT_THROW(LearnMotionTemplate({Eigen::MatrixXd(0, 39)}, 30), std::invalid_argument);
  EXPECT_THROW(LearnMotionTemplate({Eigen::MatrixXd::Zero(5, 39), Eigen::MatrixXd::Zero(5, 38)}, 30),
               std::invalid_argument);
}

// --- HDM05, leave one actor out ---------------------------------------------------------------------------

struct Clip {
  std::string cls, actor;
  Eigen::MatrixXd features;  // Template features, 30 Hz.
  PoseFeatures poses;        // 30 Hz, for d^q.
};

std::vector<Clip> LoadClips(const std::string& folder) {
  std::vector<Clip> clips;
  for (const MotionDatabaseEntry& e : ListMotionDatabase(folder)) {
    const MotionFile m = ReadMotionFile(e.path.string(), e.skeleton.string());
    const PoseFeatures poses = ComputePoseFeatures(m.model, m.motion);
    Clip c;
    c.cls = e.relative.substr(0, e.relative.find('/'));
    c.actor = e.path.filename().string().substr(4, 2);  // HDM_<actor>_...
    c.features = TemplateFeatureMatrix(ComputeRelationalFeatures(poses));
    c.poses = SubsampleFrames(poses, 4);  // 120 -> 30 Hz.
    clips.push_back(std::move(c));
  }
  return clips;
}

struct Scored {
  double cost;
  bool relevant;
};
struct PrF1 {
  double precision = 0, recall = 0, f1 = 0, tau = 0;
};
// The threshold over the pooled scores that maximises F1 (retrieved: cost <= tau).
PrF1 BestF1(std::vector<Scored> s) {
  std::sort(s.begin(), s.end(), [](const Scored& a, const Scored& b) { return a.cost < b.cost; });
  int relevant = 0;
  for (const Scored& x : s) relevant += x.relevant;
  PrF1 best;
  int tp = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    tp += s[k].relevant;
    if (k + 1 < s.size() && s[k + 1].cost == s[k].cost) continue;
    const double p = static_cast<double>(tp) / (k + 1), r = static_cast<double>(tp) / relevant;
    const double f1 = p + r > 0 ? 2 * p * r / (p + r) : 0;
    if (f1 > best.f1) best = {p, r, f1, s[k].cost};
  }
  return best;
}

TEST(MotionTemplate, Hdm05LeaveOneActorOutRetrieval) {
  MOCAP_TEST_DATA_PATH(folder, "motion/hdm05-cut-11");
  const std::vector<Clip> clips = LoadClips(folder);
  ASSERT_EQ(clips.size(), 188u);
  std::vector<std::string> classes, actors = {"bd", "bk", "dg"};
  for (const Clip& c : clips)
    if (std::find(classes.begin(), classes.end(), c.cls) == classes.end()) classes.push_back(c.cls);
  ASSERT_EQ(classes.size(), 11u);
  std::map<std::string, std::vector<Scored>> mt_scores, dtw_scores;
  int nn_correct = 0, nn_total = 0;
  double mt_search_s = 0, dtw_search_s = 0, nn_s = 0;
  CostOptions dq;
  dq.measure = CostMeasure::kQuaternions;
  for (const std::string& held_out : actors) {
    for (const std::string& cls : classes) {
      std::vector<Eigen::MatrixXd> examples;
      std::vector<const Clip*> train;
      for (const Clip& c : clips)
        if (c.actor != held_out && c.cls == cls) examples.push_back(c.features), train.push_back(&c);
      const MotionTemplate t = LearnMotionTemplate(examples, 30);
      // The DTW query: the same class's training example of median length (the template's first reference).
      std::vector<const Clip*> by_length = train;
      std::stable_sort(by_length.begin(), by_length.end(),
                       [](const Clip* a, const Clip* b) { return a->features.rows() < b->features.rows(); });
      const Clip& query = *by_length[by_length.size() / 2];
      for (const Clip& c : clips) {
        if (c.actor != held_out) continue;
        const Stopwatch a;
        const std::vector<TemplateMatch> m = SearchTemplate(t, c.features, 1);
        mt_search_s += a.ElapsedS();
        mt_scores[cls].push_back({m.at(0).cost, c.cls == cls});
        const Stopwatch b;
        SubsequenceDtwOptions one;
        const SubsequenceDtwResult r = SubsequenceDtw(ComputeCostMatrix(query.poses, c.poses, dq), one);
        dtw_search_s += b.ElapsedS();
        dtw_scores[cls].push_back({r.matches.at(0).cost / query.poses.NumFrames(), c.cls == cls});
      }
    }
    // 1-NN by whole-clip DTW on d^q: each held-out clip takes the class of its nearest training clip.
    for (const Clip& c : clips) {
      if (c.actor != held_out) continue;
      const Stopwatch s;
      double best = INFINITY;
      std::string label;
      for (const Clip& other : clips) {
        if (other.actor == held_out) continue;
        const double d = DtwDistance(ComputeCostMatrix(c.poses, other.poses, dq)).cost_per_frame_sum;
        if (d < best) best = d, label = other.cls;
      }
      nn_s += s.ElapsedS();
      nn_correct += label == c.cls;
      ++nn_total;
    }
  }
  double mt_p = 0, mt_r = 0, dtw_p = 0, dtw_r = 0;
  std::cout << std::fixed << std::setprecision(3)
            << "class                          MT precision recall   tau | DTW-dq precision recall\n";
  for (const std::string& cls : classes) {
    const PrF1 m = BestF1(mt_scores[cls]), d = BestF1(dtw_scores[cls]);
    std::cout << std::left << std::setw(30) << cls << std::right << "  " << m.precision << "  " << m.recall
              << "  " << m.tau << " |  " << d.precision << "  " << d.recall << "\n";
    mt_p += m.precision / classes.size(), mt_r += m.recall / classes.size();
    dtw_p += d.precision / classes.size(), dtw_r += d.recall / classes.size();
  }
  std::cout << "macro                           " << mt_p << "  " << mt_r << "        |  " << dtw_p << "  "
            << dtw_r << "\n1-NN DTW-dq accuracy " << static_cast<double>(nn_correct) / nn_total << " ("
            << nn_correct << "/" << nn_total << ")\nsearch time: templates " << mt_search_s
            << " s, subsequence DTW " << dtw_search_s << " s (" << 3 * classes.size() * 62
            << " clip searches each), 1-NN " << nn_s << " s\n";
  // The acceptance: macro recall >= 0.85 at precision >= 0.5 (the published 34-class result is 0.86
  // at 0.59).
  EXPECT_GE(mt_r, 0.85);
  EXPECT_GE(mt_p, 0.5);
}

}  // namespace
}  // namespace mocap
