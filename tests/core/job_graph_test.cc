#include "core/job_graph.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(JobGraph, RunsAJobOnlyAfterTheJobsItNeeds) {
  // 0 and 1 independent, 2 needs both, 3 needs 2; on four threads.
  const std::vector<JobDependencies> deps = {{}, {}, {{0, 1}, {}}, {{2}, {}}};
  std::mutex mutex;
  std::vector<bool> done(deps.size(), false);
  std::vector<bool> prerequisites_done_at_start(deps.size(), false);
  const std::vector<JobOutcome> outcomes = RunJobGraph(deps, 4, [&](int i) {
    {
      std::lock_guard lock(mutex);
      bool all = true;
      for (int j : deps[i].needs) all = all && done[j];
      prerequisites_done_at_start[i] = all;
    }
    std::lock_guard lock(mutex);
    done[i] = true;
    return JobOutcome{0, "", 0, -1};
  });
  ASSERT_EQ(outcomes.size(), deps.size());
  for (std::size_t i = 0; i < deps.size(); ++i) {
    EXPECT_TRUE(done[i]) << "job " << i;
    EXPECT_TRUE(prerequisites_done_at_start[i]) << "job " << i;
    EXPECT_TRUE(outcomes[i].Succeeded()) << "job " << i;
  }
}

TEST(JobGraph, AFailedJobBlocksWhatNeedsItAndNothingElse) {
  // 1 fails; 2 needs 1, 3 needs 2 (blocked in turn), 4 needs 0, 5 only waits for 1.
  const std::vector<JobDependencies> deps = {{}, {}, {{1}, {}}, {{2}, {}}, {{0}, {}}, {{}, {1}}};
  std::atomic<int> runs_of_blocked{0};
  std::vector<int> finished;
  const std::vector<JobOutcome> outcomes = RunJobGraph(
      deps, 2,
      [&](int i) {
        if (i == 2 || i == 3) ++runs_of_blocked;
        return i == 1 ? JobOutcome{1, "bad input", 0, -1} : JobOutcome{0, "", 0, -1};
      },
      [&](int i, const JobOutcome&) { finished.push_back(i); });
  EXPECT_EQ(runs_of_blocked, 0);
  EXPECT_EQ(outcomes[1].code, 1);
  EXPECT_EQ(outcomes[1].message, "bad input");
  EXPECT_EQ(outcomes[1].blocked_by, -1);
  EXPECT_EQ(outcomes[2].blocked_by, 1);
  EXPECT_EQ(outcomes[3].blocked_by, 2);
  EXPECT_FALSE(outcomes[3].Succeeded());
  EXPECT_TRUE(outcomes[0].Succeeded());
  EXPECT_TRUE(outcomes[4].Succeeded());
  EXPECT_TRUE(outcomes[5].Succeeded());
  EXPECT_EQ(finished.size(), deps.size());  // on_finished once per job, run or blocked.
}

// Two jobs that each wait for the other to start can only both finish when they run at the same time.
TEST(JobGraph, RunsIndependentJobsSideBySide) {
  std::mutex mutex;
  std::condition_variable cv;
  int started = 0;
  const std::vector<JobOutcome> outcomes = RunJobGraph({{}, {}}, 2, [&](int) {
    std::unique_lock lock(mutex);
    ++started;
    cv.notify_all();
    const bool met = cv.wait_for(lock, std::chrono::seconds(30), [&] { return started == 2; });
    return JobOutcome{met ? 0 : 1, met ? "" : "ran alone", 0, -1};
  });
  EXPECT_TRUE(outcomes[0].Succeeded()) << outcomes[0].message;
  EXPECT_TRUE(outcomes[1].Succeeded()) << outcomes[1].message;
}

TEST(JobGraph, NeverRunsMoreJobsThanThreads) {
  constexpr int kThreads = 2;
  std::atomic<int> running{0}, most{0};
  const std::vector<JobDependencies> deps(12);
  RunJobGraph(deps, kThreads, [&](int) {
    const int now = ++running;
    for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {
    }
    std::this_thread::yield();
    --running;
    return JobOutcome{};
  });
  EXPECT_GE(most, 1);
  EXPECT_LE(most, kThreads);
}

TEST(JobGraph, RejectsADependencyOnALaterJob) {
  EXPECT_ANY_THROW(RunJobGraph({{{1}, {}}, {}}, 1, [](int) { return JobOutcome{}; }));
}

}  // namespace
}  // namespace mocap
