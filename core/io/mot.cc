// core/io/mot.cc — OpenSim storage text (see the header).
#include "core/io/mot.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/number_format.h"

namespace mocap {

int MotTable::ColumnIndex(const std::string& label) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == label) return static_cast<int>(c);
  return -1;
}

MotTable ReadMot(const std::string& path) {
  std::istringstream in(ReadFileToString(path));
  MotTable t;
  std::string line;
  int number = 0;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) t.name = line;
    if (line.rfind("inDegrees=yes", 0) == 0) t.in_degrees = true;
    if (line.rfind("endheader", 0) == 0) {
      header_done = true;
      break;
    }
  }
  if (!header_done) throw Error(path, "", "no 'endheader' line: not an OpenSim storage file");
  if (!std::getline(in, line)) throw Error(path, "line " + std::to_string(number + 1), "no column labels");
  ++number;
  std::istringstream labels(line);
  for (std::string c; labels >> c;) t.columns.push_back(c);
  if (t.columns.empty()) throw Error(path, "line " + std::to_string(number), "no column labels");
  while (std::getline(in, line)) {
    ++number;
    std::istringstream row(line);
    std::vector<double> values;
    for (std::string token; row >> token;) {
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(x))
        throw Error(path, "line " + std::to_string(number), "'" + token + "' is not a finite number");
      values.push_back(x);
    }
    if (values.empty()) continue;
    if (values.size() != t.columns.size())
      throw Error(
          path, "line " + std::to_string(number),
          std::to_string(values.size()) + " values for " + std::to_string(t.columns.size()) + " columns");
    t.rows.push_back(std::move(values));
  }
  return t;
}

void WriteMot(const std::string& path, const MotTable& table) {
  std::string text = (table.name.empty() ? "coordinates" : table.name) +
                     "\nversion=1\nnRows=" + std::to_string(table.rows.size()) +
                     "\nnColumns=" + std::to_string(table.columns.size()) +
                     "\ninDegrees=" + (table.in_degrees ? "yes" : "no") + "\nendheader\n";
  for (std::size_t c = 0; c < table.columns.size(); ++c) text += (c ? "\t" : "") + table.columns[c];
  text += "\n";
  for (const std::vector<double>& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) text += (c ? "\t" : "") + FormatDouble(row[c]);
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

}  // namespace mocap
