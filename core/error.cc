#include "core/error.h"

namespace mocap::internal {

void ThrowCheckFailure(const char* condition, const char* file, int line, const std::string& message) {
  std::ostringstream out;
  out << message << " (check '" << condition << "' failed at " << file << ":" << line << ")";
  throw std::invalid_argument(out.str());
}

}  // namespace mocap::internal
