// core/progress.h — progress of long work on stderr: a bar with rate and ETA when stderr is a terminal,
// nothing otherwise (guide, section 5). Cheap to call in a loop: it redraws at most ten times a second.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace mocap {

class Progress {
 public:
  // `total` units of work (frames, cells, ...) named `unit`. enabled = -1: on when stderr is a terminal.
  Progress(std::string label, std::int64_t total, std::string unit = "it", int enabled = -1);
  ~Progress();  // Finishes the bar.
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Add(std::int64_t done = 1);  // Not thread-safe: call from one thread.
  void Finish();
  bool Enabled() const { return enabled_; }

 private:
  void Draw(bool final);
  std::string label_, unit_;
  std::int64_t total_, done_ = 0;
  bool enabled_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace mocap
