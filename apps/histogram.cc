#include "apps/histogram.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mocap::apps {

int Histogram::MaxCount() const {
  return counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
}

Histogram BinValues(std::span<const float> values, double lo, double hi, int num_bins) {
  MOCAP_CHECK(num_bins >= 1, "histogram: num_bins must be at least 1, got " << num_bins);
  MOCAP_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi,
              "histogram: the range must be finite with lo < hi, got [" << lo << ", " << hi << "]");
  Histogram h;
  h.edges.resize(num_bins + 1);
  for (int i = 0; i <= num_bins; ++i) h.edges[i] = lo + (hi - lo) * i / num_bins;
  h.edges.back() = hi;
  h.counts.assign(num_bins, 0);
  const double width = (hi - lo) / num_bins;
  for (const float value : values) {
    const double v = value;
    if (!(v >= lo && v <= hi)) {
      ++h.num_outside;
      continue;
    }
    // The division can land one bin off next to an edge; the edges themselves decide.
    int i = std::clamp(static_cast<int>((v - lo) / width), 0, num_bins - 1);
    while (i > 0 && v < h.edges[i]) --i;
    while (i < num_bins - 1 && v >= h.edges[i + 1]) ++i;
    ++h.counts[i];
  }
  return h;
}

}  // namespace mocap::apps
