// core/io/number_format.h — shortest decimal text that reads back to the same double (std::to_chars), for
// writers whose round trips must be exact.
#pragma once

#include <string>

namespace mocap {

std::string FormatDouble(double value);

}  // namespace mocap
