// core/stopwatch.h — wall time of a stage or a step, for summaries and reports (seconds, steady clock).
#pragma once

#include <chrono>

namespace mocap {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mocap
