// similarity/motion_template.h — motion templates (Müller and Röder, "Motion templates for automatic
// classification and retrieval of motion capture data", SCA 2006): the essence of a class of motions learned
// from example clips as a matrix of relational-feature values over time, with a weight per feature and frame
// that masks out what the examples do not agree on, and a search of a database by subsequence DTW on the
// masked cost.
//
// Features. A clip's feature matrix is frames x 39: the relational features' strengths clamped to [0, 1]
// (similarity/relational_features.h; 1 on, 0 off, in between where the relation lies between its two
// thresholds), at the features' rate (30 Hz).
//
// Learning. The reference is the example of median length. Each example is aligned to it by DTW on the mean
// absolute difference of feature vectors (dtw.h, unit step weights) and warped onto its time axis (the mean
// of the example frames the path maps to each reference frame); the template's values are the mean of the
// warped examples, their spread the mean absolute deviation from it. That is repeated with the template as the
// reference (options.iterations rounds in all). A feature-frame entry whose spread exceeds
// options.mask_spread is masked (weight 0), the others weigh 1. For boolean examples a fraction p of which
// is on, the spread is 2p(1 - p): the default 0.18 masks exactly the entries with 0.1 < p < 0.9.
//
// Search. The local cost of template frame t against database frame s is the weighted mean absolute difference
//   c(t, s) = sum_i w(t, i) |T(t, i) - Y(s, i)| / sum_i w(t, i)    (0 where every feature is masked),
// in [0, 1]. Subsequence DTW (subsequence_dtw.h) finds the matches in a clip, greedily and without overlap,
// best first; a match's cost is its matching-function value divided by the template's length, so costs of
// templates of any length compare, and a threshold tau on it chooses the hits.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "similarity/cost_matrix.h"
#include "similarity/relational_features.h"

namespace mocap {

// frames x 39: the strengths clamped to [0, 1].
Eigen::MatrixXd TemplateFeatureMatrix(const RelationalFeatures& features);

struct MotionTemplateOptions {
  int iterations = 3;         // Alignment rounds (>= 1): the first against the median-length example.
  double mask_spread = 0.18;  // Entries whose examples spread more than this are masked.
  void Check() const;
};

struct MotionTemplate {
  double frame_rate_hz = 30;
  Eigen::MatrixXd values;   // frames x 39, in [0, 1].
  Eigen::MatrixXd spread;   // frames x 39: mean absolute deviation of the warped examples.
  Eigen::MatrixXd weights;  // frames x 39: 1, or 0 where masked.
  int num_examples = 0;
  int NumFrames() const { return static_cast<int>(values.rows()); }
  double MaskedFraction() const;
};

// Throws std::invalid_argument for no examples, an empty example, examples with another number of features,
// or bad options.
MotionTemplate LearnMotionTemplate(const std::vector<Eigen::MatrixXd>& examples, double frame_rate_hz,
                                   const MotionTemplateOptions& options = {});

// Template frames x clip frames, the masked local cost above.
CostMatrix TemplateCostMatrix(const MotionTemplate& motion_template, const Eigen::MatrixXd& clip);

struct TemplateMatch {
  int first_frame = 0, last_frame = 0;  // Clip frames (features' rate), inclusive.
  double cost = 0;                      // Matching function / template frames.
};
// Every match of the template in a clip (at most max_matches; 0: no limit), best first. A clip shorter than
// the template still matches (DTW stretches it).
std::vector<TemplateMatch> SearchTemplate(const MotionTemplate& motion_template, const Eigen::MatrixXd& clip,
                                          int max_matches = 0);

}  // namespace mocap
