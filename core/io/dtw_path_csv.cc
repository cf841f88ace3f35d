#include "core/io/dtw_path_csv.h"

#include "core/error.h"
#include "core/io/csv.h"

namespace mocap {

std::vector<std::pair<int, int>> ReadDtwPathCsv(const std::string& path) {
  CsvReader csv(path);
  const int ca = csv.RequireColumn("a_frame"), cb = csv.RequireColumn("b_frame");
  std::vector<std::pair<int, int>> cells;
  while (csv.Next()) {
    const int a = csv.Int(ca), b = csv.Int(cb);
    if (a < 0) csv.Fail(ca, "negative frame " + std::to_string(a));
    if (b < 0) csv.Fail(cb, "negative frame " + std::to_string(b));
    if (!cells.empty()) {
      const auto [a0, b0] = cells.back();
      if (a < a0 || b < b0 || (a == a0 && b == b0)) {
        throw Error(path, "line " + std::to_string(csv.Line()),
                    "cell (" + std::to_string(a) + ", " + std::to_string(b) + ") after (" +
                        std::to_string(a0) + ", " + std::to_string(b0) +
                        "): a warping path is monotone (no frame goes back, each cell moves on)");
      }
    }
    cells.emplace_back(a, b);
  }
  if (cells.empty()) throw Error(path, "", "the path has no cells");
  return cells;
}

}  // namespace mocap
