#include "core/io/csv.h"

#include <limits>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/text_tokens.h"

namespace mocap {

namespace {

// Trimmed fields of a line into `fields`, reusing its storage (one allocation per file, not per row).
void Split(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos; start = comma + 1) {
    fields->push_back(TrimWhitespace(line.substr(start, comma - start)));
  }
  fields->push_back(TrimWhitespace(line.substr(start)));
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : source_(path), text_(ReadFileToString(path)) { Init(); }

CsvReader::CsvReader(std::string source_name, std::string text)
    : source_(std::move(source_name)), text_(std::move(text)) {
  Init();
}

void CsvReader::Init() {
  if (text_.find('\0') != std::string::npos) throw Error(source_, "", "not a text file (contains NUL bytes)");
  if (!Next()) throw Error(source_, "line 1", "empty file, expected a header line");
  for (std::string_view f : fields_) header_.emplace_back(f);
  fields_.clear();
}

std::optional<int> CsvReader::Column(std::string_view name) const {
  for (int i = 0; i < static_cast<int>(header_.size()); ++i) {
    if (header_[i] == name) return i;
  }
  return std::nullopt;
}

int CsvReader::RequireColumn(std::string_view name) const {
  if (auto c = Column(name)) return *c;
  throw Error(source_, "line 1", "missing column '" + std::string(name) + "'");
}

bool CsvReader::Next() {
  while (position_ < text_.size()) {
    std::size_t end = text_.find('\n', position_);
    if (end == std::string::npos) end = text_.size();
    std::string_view line(text_.data() + position_, end - position_);
    position_ = end + 1;
    ++line_;
    if (TrimWhitespace(line).empty()) continue;
    Split(line, &fields_);
    if (!header_.empty() && fields_.size() != header_.size()) {
      throw Error(
          source_, "line " + std::to_string(line_),
          "expected " + std::to_string(header_.size()) + " fields, found " + std::to_string(fields_.size()));
    }
    return true;
  }
  return false;
}

std::string_view CsvReader::Field(int column) const { return fields_.at(column); }

bool CsvReader::IsBlank(int column) const { return Field(column).empty(); }

void CsvReader::Fail(int column, const std::string& message) const {
  const std::string name = column >= 0 && column < static_cast<int>(header_.size()) ? header_[column] : "?";
  throw Error(source_, "line " + std::to_string(line_) + ", column '" + name + "'", message);
}

double CsvReader::Double(int column) const {
  const std::string_view f = Field(column);
  double value = 0;
  if (!ParseFiniteDouble(f, &value)) Fail(column, "expected a finite number, found '" + std::string(f) + "'");
  return value;
}

int CsvReader::Int(int column) const {
  const std::string_view f = Field(column);
  long long value = 0;
  if (!ParseInteger(f, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), &value)) {
    Fail(column, "expected an integer, found '" + std::string(f) + "'");
  }
  return static_cast<int>(value);
}

std::optional<double> CsvReader::OptionalDouble(int column) const {
  if (IsBlank(column)) return std::nullopt;
  return Double(column);
}

std::string CsvReader::Where() const { return source_ + ":line " + std::to_string(line_); }

}  // namespace mocap
