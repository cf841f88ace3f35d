#include "core/error.h"

namespace mocap::internal {

void ThrowInternalCheckFailure(const char* condition, const char* file, int line,
                               const std::string& message) {
  std::ostringstream out;
  out << message << " (check '" << condition << "' failed at " << file << ":" << line << ")";
  throw InternalError(out.str());
}

}  // namespace mocap::internal
