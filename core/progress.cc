#include "core/progress.h"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace mocap {

Progress::Progress(std::string label, std::int64_t total, std::string unit, int enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(std::max<std::int64_t>(total, 1)),
      enabled_(enabled < 0 ? ::isatty(STDERR_FILENO) == 1 : enabled == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Add(std::int64_t done) {
  done_ += done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ > std::chrono::milliseconds(100)) {
    last_draw_ = now;
    Draw(false);
  }
}

void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) Draw(true);
}

void Progress::Draw(bool final) {
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = std::min(1.0, static_cast<double>(done_) / total_);
  const double rate = elapsed_s > 0 ? done_ / elapsed_s : 0;
  const double eta_s = rate > 0 ? (total_ - done_) / rate : 0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% %.3g %s/s ETA %.0fs ", label_.c_str(), filled,
               "##############################", kWidth - filled, "", 100 * fraction, rate, unit_.c_str(),
               std::max(0.0, eta_s));
  if (final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace mocap
