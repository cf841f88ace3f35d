// core/job_graph.cc — one mutex guards the job states; workers take the first ready job and wait on a
// condition variable when none is ready yet.
#include "core/job_graph.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/error.h"

namespace mocap {

std::vector<JobOutcome> RunJobGraph(const std::vector<JobDependencies>& deps, int num_threads,
                                    const std::function<JobOutcome(int)>& run,
                                    const std::function<void(int, const JobOutcome&)>& on_finished) {
  const int n = static_cast<int>(deps.size());
  for (int i = 0; i < n; ++i) {
    for (int j : deps[i].needs) MOCAP_CHECK(j >= 0 && j < i, "job " << i << " needs job " << j);
    for (int j : deps[i].waits_for) MOCAP_CHECK(j >= 0 && j < i, "job " << i << " waits for job " << j);
  }
  enum class State { kPending, kRunning, kDone };
  std::vector<State> state(n, State::kPending);
  std::vector<JobOutcome> outcomes(n);
  std::mutex mutex;
  std::condition_variable changed;
  int num_pending = n;

  auto finish = [&](int i, JobOutcome outcome) {  // With the mutex held.
    outcomes[i] = std::move(outcome);
    state[i] = State::kDone;
    if (on_finished) on_finished(i, outcomes[i]);
    changed.notify_all();
  };
  auto worker = [&] {
    std::unique_lock lock(mutex);
    while (num_pending > 0) {
      int ready = -1;
      for (int i = 0; i < n && ready < 0; ++i) {
        if (state[i] != State::kPending) continue;
        bool waiting = false;
        int failed = -1;
        for (int j : deps[i].needs) {
          if (state[j] != State::kDone)
            waiting = true;
          else if (!outcomes[j].Succeeded() && failed < 0)
            failed = j;
        }
        for (int j : deps[i].waits_for) waiting = waiting || state[j] != State::kDone;
        if (failed >= 0) {
          --num_pending;
          finish(i, {1, "", 0, failed});
        } else if (!waiting) {
          ready = i;
        }
      }
      if (ready < 0) {
        if (num_pending > 0) changed.wait(lock);
        continue;
      }
      state[ready] = State::kRunning;
      --num_pending;
      lock.unlock();
      JobOutcome outcome = run(ready);
      lock.lock();
      finish(ready, std::move(outcome));
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::clamp(num_threads, 1, std::max(n, 1)); ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return outcomes;
}

}  // namespace mocap
