#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#ifndef MOCAP_TSAN
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#endif

namespace mocap {
namespace {

int ThreadsFromEnvironment() {
  const char* text = std::getenv("MOCAP_THREADS");
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (text == nullptr || *text == '\0') return cores;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  if (*end != '\0' || n < 1 || n > 4096) {
    std::cerr << "warning: MOCAP_THREADS='" << text << "' is not a positive integer; using " << cores
              << " threads\n";
    return cores;
  }
  return static_cast<int>(n);
}

#ifndef MOCAP_TSAN
// TBB's own limit follows MOCAP_THREADS for the process's life.
struct TbbLimit {
  explicit TbbLimit(int n)
      : control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n)) {}
  tbb::global_control control;
};
#endif

}  // namespace

int MaxThreads() {
  static const int threads = [] {
    const int n = ThreadsFromEnvironment();
#ifndef MOCAP_TSAN
    static TbbLimit limit(n);
#endif
    return n;
  }();
  return threads;
}

#ifndef MOCAP_TSAN

void ParallelFor(int begin, int end, const std::function<void(int)>& body, int max_threads) {
  if (end <= begin) return;
  const int limit = MaxThreads();
  const int threads = max_threads > 0 ? std::min(max_threads, limit) : limit;
  if (threads == 1 || end - begin == 1) {
    for (int i = begin; i < end; ++i) body(i);
  } else if (max_threads > 0 && max_threads < limit) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(begin, end, body); });
  } else {
    tbb::parallel_for(begin, end, body);
  }
}

void RunConcurrently(const std::function<void()>& background, const std::function<void()>& foreground) {
  if (MaxThreads() == 1) {
    foreground();
    background();
    return;
  }
  tbb::task_group group;
  group.run(background);
  try {
    foreground();
  } catch (...) {
    try {
      group.wait();
    } catch (...) {
    }
    throw;
  }
  group.wait();
}

#else  // MOCAP_TSAN: the same contracts on std::threads.

void ParallelFor(int begin, int end, const std::function<void(int)>& body, int max_threads) {
  if (end <= begin) return;
  const int limit = MaxThreads();
  const int threads = std::min(end - begin, max_threads > 0 ? std::min(max_threads, limit) : limit);
  std::atomic<int> next{begin};
  std::atomic<bool> failed{false};
  std::exception_ptr first;
  std::mutex first_mutex;
  auto work = [&] {
    for (int i = next++; i < end && !failed; i = next++) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(first_mutex);
        if (!first) first = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  if (first) std::rethrow_exception(first);
}

void RunConcurrently(const std::function<void()>& background, const std::function<void()>& foreground) {
  if (MaxThreads() == 1) {
    foreground();
    background();
    return;
  }
  std::exception_ptr background_error, foreground_error;
  std::thread worker([&] {
    try {
      background();
    } catch (...) {
      background_error = std::current_exception();
    }
  });
  try {
    foreground();
  } catch (...) {
    foreground_error = std::current_exception();
  }
  worker.join();
  if (foreground_error) std::rethrow_exception(foreground_error);
  if (background_error) std::rethrow_exception(background_error);
}

#endif

}  // namespace mocap
