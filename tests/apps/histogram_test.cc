#include "apps/histogram.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace mocap::apps {
namespace {

int Sum(const Histogram& h) { return std::accumulate(h.counts.begin(), h.counts.end(), 0); }

TEST(Histogram, CountsSumToTheNumberOfValuesInRange) {
  std::vector<float> values;
  for (int i = 0; i < 1000; ++i) values.push_back(static_cast<float>(std::fmod(i * 0.618034, 1.0) * 3));
  const Histogram h = BinValues(values, 0, 3, 7);
  ASSERT_EQ(h.counts.size(), 7u);
  EXPECT_EQ(Sum(h), 1000);
  EXPECT_EQ(h.num_outside, 0);
}

TEST(Histogram, EdgesAreEqualAndEndOnTheRange) {
  const Histogram h = BinValues(std::vector<float>{}, -1, 2, 6);
  ASSERT_EQ(h.edges.size(), 7u);
  EXPECT_EQ(h.edges.front(), -1);
  EXPECT_EQ(h.edges.back(), 2);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(h.edges[i + 1] - h.edges[i], 0.5, 1e-15);
  EXPECT_EQ(Sum(h), 0);
  EXPECT_EQ(h.MaxCount(), 0);
}

TEST(Histogram, AValueOnAnInteriorEdgeGoesToTheBinAbove) {
  EXPECT_EQ(BinValues(std::vector<float>{0.25f, 0.5f}, 0, 1, 4).counts, (std::vector<int>{0, 1, 1, 0}));
  // 14 bins over [0, 9]: edge 7 is 4.5 exactly, but 4.5 / (9 / 14.) is 6.999999999999999, which truncation
  // alone would put in bin 6.
  const Histogram h = BinValues(std::vector<float>{4.5f}, 0, 9, 14);
  ASSERT_EQ(h.edges[7], 4.5);
  EXPECT_EQ(h.counts[7], 1);
  EXPECT_EQ(h.counts[6], 0);
}

TEST(Histogram, TheUpperEndIsInTheLastBinAndTheLowerInTheFirst) {
  const Histogram h = BinValues(std::vector<float>{0.f, 1.f, 1.f}, 0, 1, 5);
  EXPECT_EQ(h.counts, (std::vector<int>{1, 0, 0, 0, 2}));
  EXPECT_EQ(h.MaxCount(), 2);
}

TEST(Histogram, ValuesOutsideTheRangeAndNanAreCountedApart) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Histogram h = BinValues(std::vector<float>{-0.1f, 0.5f, 1.5f, nan}, 0, 1, 2);
  EXPECT_EQ(h.counts, (std::vector<int>{0, 1}));
  EXPECT_EQ(h.num_outside, 3);
  EXPECT_EQ(Sum(h) + h.num_outside, 4);
}

TEST(Histogram, RejectsAnEmptyRangeOrNoBins) {
  EXPECT_THROW(BinValues(std::vector<float>{1.f}, 1, 1, 3), std::invalid_argument);
  EXPECT_THROW(BinValues(std::vector<float>{1.f}, 0, 1, 0), std::invalid_argument);
  EXPECT_THROW(BinValues(std::vector<float>{1.f}, 0, std::nan(""), 3), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::apps
