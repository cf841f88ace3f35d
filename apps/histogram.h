// apps/histogram.h — counting values into equal-width bins, for the figures that draw histograms.
#pragma once

#include <span>
#include <vector>

namespace mocap::apps {

struct Histogram {
  std::vector<double> edges;  // num_bins + 1, increasing: bin i is [edges[i], edges[i + 1]).
  std::vector<int> counts;    // num_bins.
  int num_outside = 0;        // Values below edges.front(), above edges.back(), or not finite.
  int MaxCount() const;       // 0 when every bin is empty.
};

// Counts values into num_bins equal bins over [lo, hi]. Every bin is half-open, [edges[i], edges[i + 1]),
// except the last, which also holds hi: a value exactly on an interior edge goes to the bin above that edge.
// Throws std::invalid_argument unless num_bins >= 1 and lo < hi (both finite).
Histogram BinValues(std::span<const float> values, double lo, double hi, int num_bins);

}  // namespace mocap::apps
