#include "core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(ParallelFor, RunsEveryIndexOnce) {
  constexpr int kBegin = 3, kEnd = 10'003;
  std::vector<std::atomic<int>> runs(kEnd);
  ParallelFor(kBegin, kEnd, [&](int i) { ++runs[i]; });
  for (int i = 0; i < kEnd; ++i) EXPECT_EQ(runs[i].load(), i < kBegin ? 0 : 1) << i;
}

TEST(ParallelFor, EmptyRangeRunsNothing) {
  int runs = 0;
  ParallelFor(5, 5, [&](int) { ++runs; });
  ParallelFor(5, 2, [&](int) { ++runs; });
  EXPECT_EQ(runs, 0);
}

TEST(ParallelFor, OneThreadRunsInOrderOnTheCallingThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> order;
  bool elsewhere = false;
  ParallelFor(
      0, 100,
      [&](int i) {
        order.push_back(i);
        elsewhere = elsewhere || std::this_thread::get_id() != caller;
      },
      1);
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
  EXPECT_FALSE(elsewhere);
}

TEST(ParallelFor, RethrowsABodysException) {
  std::atomic<int> runs{0};
  EXPECT_THROW(ParallelFor(0, 1000,
                           [&](int i) {
                             ++runs;
                             if (i == 17) throw std::runtime_error("body 17");
                           }),
               std::runtime_error);
  EXPECT_GE(runs.load(), 1);
}

TEST(RunConcurrently, RunsBothAndWaitsForBoth) {
  std::atomic<int> background{0}, foreground{0};
  RunConcurrently([&] { background = 1; }, [&] { foreground = 2; });
  EXPECT_EQ(background.load(), 1);
  EXPECT_EQ(foreground.load(), 2);
}

TEST(RunConcurrently, RethrowsEitherSidesException) {
  EXPECT_THROW(RunConcurrently([] {}, [] { throw std::runtime_error("fore"); }), std::runtime_error);
  EXPECT_THROW(RunConcurrently([] { throw std::runtime_error("back"); }, [] {}), std::runtime_error);
}

TEST(MaxThreads, IsAtLeastOne) { EXPECT_GE(MaxThreads(), 1); }

}  // namespace
}  // namespace mocap
