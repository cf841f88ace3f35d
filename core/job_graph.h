// core/job_graph.h — running jobs that depend on each other in parallel, as `mocap pipeline` runs its stages
// and takes: a job starts once every job it needs has succeeded (and every job it waits for has finished), at most `num_threads` at a time, the
// ready job with the smallest index first. A job whose prerequisite failed is not run and is reported as
// blocked by that prerequisite, so that the jobs that do not need it still complete.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace mocap {

struct JobOutcome {
  int code = 0;         // Exit code: 0 success.
  std::string message;  // Why it failed (empty on success).
  double seconds = 0;   // Wall time of the job.
  int blocked_by = -1;  // Not run: the index of a prerequisite that failed (or was itself blocked).
  bool Succeeded() const { return code == 0 && blocked_by < 0; }
};

// What job i waits for: jobs of smaller index.
struct JobDependencies {
  std::vector<int> needs;      // Must have succeeded, else job i is blocked.
  std::vector<int> waits_for;  // Must have finished, either way (job i itself looks at what they left).
};

// Runs run(i) for every job i = 0 .. deps.size() - 1 once its dependencies are met, on up to num_threads
// threads (< 1: one). run must not throw; it is called from worker threads, so what it
// shares must be thread-safe. on_finished(i, outcome) is called once per job, run or blocked, one call at a
// time, in finish order. Returns the outcomes in job order (not finish order).
std::vector<JobOutcome> RunJobGraph(const std::vector<JobDependencies>& deps, int num_threads,
                                    const std::function<JobOutcome(int)>& run,
                                    const std::function<void(int, const JobOutcome&)>& on_finished = {});

}  // namespace mocap
