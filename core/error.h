// core/error.h — how mocap reports problems (guide, section 6). Three classes, each with its own exit code
// in apps/ (apps/exit_status.h), the only place that catches to print:
//
// - Bad content of an input file (truncated, malformed, wrong units, an unknown name): mocap::Error, whose
//   message reads "FILE:PLACE: message", PLACE being a line, a byte offset, a JSON path, a frame or a camera.
//   Exit 1.
// - A caller passed a bad value (an option out of range, an index outside a motion, a type's own validation
//   naming the field): std::invalid_argument through MOCAP_CHECK, with the message only. When the value came
//   from a file, the reader that loaded it wraps the exception once with the file and the place
//   (WithInputContext), so it becomes a mocap::Error. When it came from the command line, it is a usage
//   error. Exit 2.
// - A broken internal invariant (a bug, not something any input can cause): mocap::InternalError through
//   MOCAP_INTERNAL_CHECK, the only message that shows the checked expression and the source line. Exit 1.
//
// Expected numerical outcomes (nearly parallel rays, an optimisation that did not converge) are returned in a
// result or summary, never thrown.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace mocap {

// A problem with input data. what() reads "FILE:PLACE: message" (PLACE omitted when empty).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const std::string& file, const std::string& place, const std::string& message)
      : std::runtime_error(file + (place.empty() ? "" : ":" + place) + ": " + message) {}
};

// A broken internal invariant. what() reads "message (check 'COND' failed at FILE:LINE)".
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

// Runs f() and returns its result; a std::invalid_argument thrown by it (a type's own validation, naming the
// field) becomes mocap::Error(file, place, its message). Readers call it once around the constructor or
// Check() of what they built, instead of repeating that validation. Other exceptions pass unchanged. place is
// read when the exception is caught, so a caller may pass a string that f updates as it goes.
template <class F>
decltype(auto) WithInputContext(const std::string& file, const std::string& place, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::invalid_argument& e) {
    throw Error(file, place, e.what());
  }
}

namespace internal {
[[noreturn]] void ThrowInternalCheckFailure(const char* condition, const char* file, int line,
                                            const std::string& message);
}  // namespace internal

}  // namespace mocap

// MOCAP_CHECK(cond, message): throws std::invalid_argument(message) when cond is false. message may use
// stream syntax: MOCAP_CHECK(n > 0, "n must be positive, got " << n). The message names the value and what
// was expected; it carries no expression or source line, since it is meant for the person who passed the
// value.
#define MOCAP_CHECK(cond, message)                            \
  do {                                                        \
    if (!(cond)) {                                            \
      std::ostringstream mocap_check_stream_;                 \
      mocap_check_stream_ << message;                         \
      throw std::invalid_argument(mocap_check_stream_.str()); \
    }                                                         \
  } while (false)

// MOCAP_INTERNAL_CHECK(cond, message): throws mocap::InternalError("message (check 'cond' failed at
// file:line)") when cond is false. Only for invariants that no input can break.
#define MOCAP_INTERNAL_CHECK(cond, message)                                                               \
  do {                                                                                                    \
    if (!(cond)) {                                                                                        \
      std::ostringstream mocap_check_stream_;                                                             \
      mocap_check_stream_ << message;                                                                     \
      ::mocap::internal::ThrowInternalCheckFailure(#cond, __FILE__, __LINE__, mocap_check_stream_.str()); \
    }                                                                                                     \
  } while (false)
