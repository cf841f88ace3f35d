#include "apps/matrix_file.h"

#include <bit>
#include <cstdint>
#include <cstring>

namespace mocap::apps {

std::string EncodeMatrixFile(int rows, int cols, const double* row_major_values) {
  static_assert(std::endian::native == std::endian::little, "matrix files are written little-endian");
  std::string bytes = "MOCAPMAT";
  auto put32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  put32(1);
  put32(static_cast<std::uint32_t>(rows));
  put32(static_cast<std::uint32_t>(cols));
  put32(1);
  const std::size_t offset = bytes.size(), n = static_cast<std::size_t>(rows) * cols;
  bytes.resize(offset + sizeof(double) * n);
  std::memcpy(bytes.data() + offset, row_major_values, sizeof(double) * n);
  return bytes;
}

}  // namespace mocap::apps
