#include "core/io/byte_buffer.h"

#include <sstream>

#include "core/error.h"

namespace mocap {

void AppendString(std::string& out, const std::string& s) {
  AppendField<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}

std::string ByteReader::TakeString() {
  const auto n = Take<std::uint32_t>();
  Need(n);
  std::string s = bytes_.substr(offset_, n);
  offset_ += n;
  return s;
}

int ByteReader::TakeCount(std::size_t item_bytes, const char* what) {
  const std::size_t at = offset_;
  const auto n = Take<std::int32_t>();
  if (n < 0 || static_cast<std::size_t>(n) * item_bytes > left()) {
    std::ostringstream m;
    m << what << " count " << n << " does not fit the " << left() << " bytes left";
    Fail(m.str(), at);
  }
  return n;
}

void ByteReader::Fail(const std::string& what, std::size_t at) const {
  std::ostringstream m;
  m << "byte " << at << ": " << what;
  throw Error(name_, "", m.str());
}

void ByteReader::Need(std::size_t n) const {
  if (n > left()) {
    std::ostringstream m;
    m << "truncated: needs " << n << " bytes, " << left() << " left";
    Fail(m.str(), offset_);
  }
}

}  // namespace mocap
