// core/error.h — how mocap reports problems (guide, section 6).
//
// - Caller mistakes (a bad option, an index out of range) throw std::invalid_argument through MOCAP_CHECK.
// - Problems with a file (truncated, malformed, wrong units) throw mocap::Error, whose message names the file
// and the
//   place (line, byte offset, frame, camera) and what was expected.
// - Expected numerical outcomes (nearly parallel rays, an optimisation that did not converge) are returned in
// a
//   result or summary, never thrown.
// Only apps/ catches, prints the message and sets the exit code.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace mocap {

// A problem with input data. what() reads "FILE:PLACE: message" (PLACE omitted when empty).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const std::string& file, const std::string& place, const std::string& message)
      : std::runtime_error(file + (place.empty() ? "" : ":" + place) + ": " + message) {}
};

namespace internal {
[[noreturn]] void ThrowCheckFailure(const char* condition, const char* file, int line,
                                    const std::string& message);
}  // namespace internal

}  // namespace mocap

// MOCAP_CHECK(cond, message): throws std::invalid_argument("message (check 'cond' failed at file:line)") when
// cond is false. message may use stream syntax: MOCAP_CHECK(n > 0, "n must be positive, got " << n).
#define MOCAP_CHECK(cond, message)                                                                \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::ostringstream mocap_check_stream_;                                                     \
      mocap_check_stream_ << message;                                                             \
      ::mocap::internal::ThrowCheckFailure(#cond, __FILE__, __LINE__, mocap_check_stream_.str()); \
    }                                                                                             \
  } while (false)
