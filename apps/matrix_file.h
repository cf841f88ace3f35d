// apps/matrix_file.h — the binary matrix file the commands write (selfsim.bin, distances.bin), little-endian:
// bytes 0-7 the magic "MOCAPMAT", then uint32 version (1), uint32 rows, uint32 cols, uint32 element type
// (1 = float64), then rows * cols float64 values, row-major.
#pragma once

#include <string>

namespace mocap::apps {

std::string EncodeMatrixFile(int rows, int cols, const double* row_major_values);

}  // namespace mocap::apps
