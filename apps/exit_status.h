// apps/exit_status.h — how the command line turns an exception into a message and an exit code (guide,
// section 5), in one function that main() uses and the tests call:
//
//   exception                                          exit  message
//   mocap::apps::UsageError, CLI::ParseError,           2     "usage error: ..."
//   std::invalid_argument (a bad command-line value)
//   mocap::Error (bad content of an input file)         1     "error: FILE:PLACE: ..."
//   mocap::InternalError (a broken invariant)           1     "internal error: ... (check 'COND' failed at
//                                                             FILE:LINE) (please report)"
//   std::bad_alloc                                      1     "error: out of memory"
//   std::filesystem::filesystem_error (an output        1     "error: PATH: cannot create directories: Not a
//   folder that cannot be made, ...)                          directory"
//   any other std::exception                            1     "error: ..."
//   anything else                                       1     "internal error: unknown exception (please
//                                                             report)"
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace mocap::apps {

// Exit codes (guide, section 5).
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure =
    1;  // Bad input file, a stage that could not produce a usable result, a bug.
inline constexpr int kExitUsage = 2;  // A bad command-line value.

// A bad command-line value: the message names the option and what was expected.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct ExitStatus {
  int code = kExitFailure;
  std::string message;  // "usage error: ...", "error: ..." or "internal error: ... (please report)".
};

// The exit code and message for an exception that ended a command (see the table above).
ExitStatus ExitStatusFor(const std::exception_ptr& error);

}  // namespace mocap::apps
