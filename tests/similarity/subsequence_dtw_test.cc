#include "similarity/subsequence_dtw.h"

#include <gtest/gtest.h>

#include "tests/similarity/dtw_reference.h"

namespace mocap {
namespace {

TEST(SubsequenceDtw, MatchingFunctionIsTheBestCostOverAllStarts) {
  // Reference: for every start s, the classic DTW of the query against take[s..e] (reference implementation);
  // the matching function at e is the minimum over s.
  const CostMatrix c = testing::RandomCostMatrix(6, 25, 12);
  const SubsequenceDtwResult r = SubsequenceDtw(c);
  for (int e = 0; e < 25; ++e) {
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= e; ++s) {
      const CostMatrix part = c.middleCols(s, e - s + 1);
      best = std::min(best, testing::ReferenceDtw(part, {}).total_cost);
    }
    EXPECT_NEAR(r.matching_function[e], best, 1e-12) << "end " << e;
  }
}

TEST(SubsequenceDtw, FindsPlantedExcerptsAsNonOverlappingMatches) {
  // The take is noise in [0.5, 1.5]; the query matches (cost ~0) along two planted diagonal stretches.
  CostMatrix c = testing::RandomCostMatrix(10, 200, 13).array() + 0.5;
  for (int i = 0; i < 10; ++i) {
    c(i, 40 + i) = 0.01;       // Excerpt at 40..49, same speed.
    c(i, 120 + 2 * i) = 0.02;  // Excerpt at 120..138, half speed: the horizontal steps in between cost more.
    c(i, 121 + 2 * i) = 0.02;
  }
  SubsequenceDtwOptions options;
  options.num_matches = 3;
  const SubsequenceDtwResult r = SubsequenceDtw(c, options);
  ASSERT_EQ(r.matches.size(), 3u);
  EXPECT_EQ(r.matches[0].start, 40);
  EXPECT_EQ(r.matches[0].end, 49);
  // The half-speed stretch is entered and left on its second and second-to-last cheap cell: (0, 121) -> (1,
  // 122) is a diagonal step, and 19 cheap cells cost less than 20.
  EXPECT_EQ(r.matches[1].start, 121);
  EXPECT_EQ(r.matches[1].end, 138);
  for (std::size_t k = 0; k < r.matches.size(); ++k) {
    const SubsequenceMatch& m = r.matches[k];
    EXPECT_EQ(m.path.front(), (PathCell{0, m.start}));
    EXPECT_EQ(m.path.back(), (PathCell{9, m.end}));
    EXPECT_DOUBLE_EQ(m.cost, r.matching_function[m.end]);
    for (std::size_t l = 0; l < k; ++l) {
      EXPECT_TRUE(m.end < r.matches[l].start || m.start > r.matches[l].end) << "matches overlap";
      EXPECT_GE(m.cost, r.matches[l].cost);
    }
  }
}

TEST(SubsequenceDtw, RejectsBadInput) {
  EXPECT_THROW(SubsequenceDtw(CostMatrix(0, 3)), std::invalid_argument);
  SubsequenceDtwOptions options;
  options.num_matches = 0;
  EXPECT_THROW(SubsequenceDtw(CostMatrix::Ones(2, 3), options), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
