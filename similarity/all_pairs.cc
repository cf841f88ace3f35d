#include "similarity/all_pairs.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "core/parallel.h"
#include "similarity/dtw.h"

namespace mocap {

std::vector<ClipPair> AllClipPairs(const std::vector<int>& num_frames) {
  std::vector<ClipPair> pairs;
  const int n = static_cast<int>(num_frames.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      pairs.push_back({a, b, static_cast<std::int64_t>(num_frames[a]) * num_frames[b]});
  return pairs;
}

std::vector<std::vector<int>> ScheduleAllPairs(const std::vector<ClipPair>& pairs, int parts) {
  MOCAP_CHECK(parts >= 1, "parts must be >= 1, got " << parts);
  std::vector<int> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return pairs[x].cells > pairs[y].cells; });
  std::vector<std::vector<int>> share(parts);
  std::vector<std::int64_t> load(parts, 0);
  for (int p : order) {
    const int part = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    share[part].push_back(p);
    load[part] += pairs[p].cells;
  }
  for (auto& s : share) std::sort(s.begin(), s.end());
  return share;
}

void ComputePairDistances(const std::vector<PoseFeatures>& clips, const std::vector<ClipPair>& pairs,
                          const std::vector<int>& which, const CostOptions& options,
                          std::vector<double>& matrix, int max_threads) {
  const std::size_t n = clips.size();
  MOCAP_CHECK(matrix.size() == n * n, "the matrix holds " << matrix.size() << " values, not " << n << "^2");
  ParallelFor(
      0, static_cast<int>(which.size()),
      [&](int k) {
        const ClipPair& p = pairs[which[k]];
        const double d = DtwDistance(ComputeCostMatrix(clips[p.a], clips[p.b], options)).cost_per_frame_sum;
        matrix[p.a * n + p.b] = matrix[p.b * n + p.a] = d;
      },
      max_threads);
}

}  // namespace mocap
