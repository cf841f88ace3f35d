// core/io/mot.h — OpenSim's storage files (.mot, .sto): a header ending at the line "endheader" (with
// "inDegrees=yes|no" among its lines), then a line of column labels (the first "time") and one row of numbers
// per sample, separated by tabs or spaces. The table as read: labels and rows, values as written (degrees
// stay degrees: in_degrees says which).
#pragma once

#include <string>
#include <vector>

namespace mocap {

struct MotTable {
  std::string name;  // The header's first line.
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  bool in_degrees = false;
  int ColumnIndex(const std::string& label) const;  // -1 when absent.
};

// Errors (mocap::Error "FILE:line N: ...") for a missing endheader or labels, a row whose number of values
// differs from the labels', a value that is not a finite number.
MotTable ReadMot(const std::string& path);

// Writes atomically: name, version=1, nRows, nColumns, inDegrees, endheader, labels, rows (tab-separated,
// shortest round-trip numbers).
void WriteMot(const std::string& path, const MotTable& table);

}  // namespace mocap
