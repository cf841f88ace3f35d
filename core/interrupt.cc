#include "core/interrupt.h"

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace mocap {
namespace {

constexpr int kMaxPathBytes = 4096;

// A slot is free (0), being filled (1) or armed (2); the handler only reads armed slots.
struct TemporarySlot {
  std::atomic<int> state{0};
  char path[kMaxPathBytes];
};
TemporarySlot temporary_slots[kMaxTemporaryFiles];
std::atomic<pid_t> child_slots[kMaxChildProcesses];

void OnInterrupt(int signal) {
  for (TemporarySlot& slot : temporary_slots) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
  for (std::atomic<pid_t>& child : child_slots) {
    const pid_t pid = child.load();
    if (pid > 0) ::kill(pid, signal);
  }
  const char message[] = "mocap: interrupted; outputs written so far are complete, the partial one removed\n";
  const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
  (void)ignored;
  ::_exit(128 + signal);
}

}  // namespace

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

TemporaryFileGuard::TemporaryFileGuard(const char* path) {
  if (std::strlen(path) >= static_cast<std::size_t>(kMaxPathBytes)) return;
  for (int i = 0; i < kMaxTemporaryFiles; ++i) {
    int expected = 0;
    if (temporary_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::strcpy(temporary_slots[i].path, path);
      temporary_slots[i].state.store(2);
      slot_ = i;
      return;
    }
  }
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ >= 0) temporary_slots[slot_].state.store(0);
}

ChildProcessGuard::ChildProcessGuard(pid_t pid) {
  for (int i = 0; i < kMaxChildProcesses; ++i) {
    pid_t expected = 0;
    if (child_slots[i].compare_exchange_strong(expected, pid)) {
      slot_ = i;
      return;
    }
  }
}

ChildProcessGuard::~ChildProcessGuard() {
  if (slot_ >= 0) child_slots[slot_].store(0);
}

}  // namespace mocap
