// core/interrupt.h — stopping cleanly on SIGINT and SIGTERM: the outputs already written stay (they are
// complete: core/io/file_util.h writes through a temporary file and a rename), the one being written is
// removed, child processes get the same signal, and the process exits with 128 + the signal (130 for
// SIGINT, the guide's "interrupted").
//
// The handler only does what is safe in a signal handler: it unlinks the registered temporary files, sends
// the signal to the registered children, writes one line to stderr and calls _exit. Registration is
// lock-free and bounded (kMaxTemporaryFiles files written at once, kMaxChildProcesses children); past the
// bound a file or child is simply not registered, and an interrupt then leaves its temporary file behind,
// as SIGKILL does (`mocap pipeline --resume` removes such leftovers).
#pragma once

#include <sys/types.h>

namespace mocap {

inline constexpr int kMaxTemporaryFiles = 64;
inline constexpr int kMaxChildProcesses = 64;

// Installs the handler for SIGINT and SIGTERM (apps/main.cc, once, before any command runs).
void InstallInterruptHandler();

// Registers a temporary file for removal on interrupt, for the object's life.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const char* path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

// Registers a running child process, which gets the signal on interrupt, for the object's life.
class ChildProcessGuard {
 public:
  explicit ChildProcessGuard(pid_t pid);
  ~ChildProcessGuard();
  ChildProcessGuard(const ChildProcessGuard&) = delete;
  ChildProcessGuard& operator=(const ChildProcessGuard&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace mocap
