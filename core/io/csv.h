// core/io/csv.h — a small reader for the project's comma-separated files (obs.csv, markers.csv, angles.csv,
// ...): one header line naming the columns, then rows; LF or CRLF; no quoting (our fields never contain
// commas); blank lines are skipped. Every parse error names the file, the 1-based line and the column.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mocap {

class CsvReader {
 public:
  // Reads the whole file and its header. Throws mocap::Error when the file cannot be read or is empty.
  explicit CsvReader(const std::string& path);
  // Parses text as if it were the file `source_name` (for tests and in-memory data).
  CsvReader(std::string source_name, std::string text);

  // Index of a header column; std::nullopt when absent.
  std::optional<int> Column(std::string_view name) const;
  // Like Column, but throws mocap::Error("FILE:line 1: missing column 'name'") when absent.
  int RequireColumn(std::string_view name) const;
  const std::vector<std::string>& Header() const { return header_; }

  // Moves to the next non-blank row; false at the end. Throws mocap::Error when the row has fewer fields than
  // the header or more.
  bool Next();
  int Line() const { return line_; }         // 1-based line of the current row.
  std::string_view Field(int column) const;  // Raw text of a field of the current row.
  bool IsBlank(int column) const;            // Empty or whitespace only.
  double Double(int column) const;           // Finite number, else mocap::Error naming line and column.
  int Int(int column) const;                 // Integer, else mocap::Error.
  std::optional<double> OptionalDouble(int column) const;  // Blank field -> nullopt.
  // "FILE:line L" for the caller's own messages.
  std::string Where() const;
  [[noreturn]] void Fail(int column, const std::string& message) const;

 private:
  void Init();
  std::string source_;
  std::string text_;
  std::size_t position_ = 0;
  int line_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string_view> fields_;
};

}  // namespace mocap
