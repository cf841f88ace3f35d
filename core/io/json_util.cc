#include "core/io/json_util.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap {

namespace {

// nlohmann's what() without its "[json.exception.parse_error.101] " prefix and without its own "parse error
// at line L, column C: " (ours counts lines the same way and comes first).
std::string Reason(const nlohmann::json::exception& e) {
  std::string reason = e.what();
  if (const auto p = reason.find("] "); reason.starts_with("[json.exception.") && p != std::string::npos) {
    reason = reason.substr(p + 2);
  }
  if (reason.starts_with("parse error at line ")) {
    if (const auto p = reason.find(": "); p != std::string::npos) reason = reason.substr(p + 2);
  }
  return reason;
}

// The DOM parser, reporting every error with its place in the text: nlohmann passes the offset to the SAX
// handler also for the errors it throws without one (out_of_range.406, a number that overflows a double).
class LocatingDomParser : public nlohmann::detail::json_sax_dom_parser<nlohmann::json> {
 public:
  LocatingDomParser(nlohmann::json& result, const std::string& source_name, const std::string& text)
      : json_sax_dom_parser(result), source_name_(source_name), text_(text) {}

  template <class Exception>
  bool parse_error(std::size_t position, const std::string& last_token, const Exception& e) {
    // position counts the characters read, up to and including the offending token's last one.
    const std::size_t end = position > 0 ? position - 1 : 0;
    const std::size_t start = e.id == 406 && last_token.size() <= end ? end + 1 - last_token.size() : end;
    throw Error(source_name_, LineColumnOfOffset(text_, start), "invalid JSON: " + Reason(e));
  }

 private:
  const std::string& source_name_;
  const std::string& text_;
};

}  // namespace

nlohmann::json ParseJson(const std::string& source_name, const std::string& text) {
  nlohmann::json result;
  LocatingDomParser parser(result, source_name, text);
  try {
    nlohmann::json::sax_parse(text, &parser);
  } catch (const nlohmann::json::exception& e) {
    // Not expected (every parse error goes through LocatingDomParser); the file is still the one to blame.
    throw Error(source_name, "", "invalid JSON: " + Reason(e));
  }
  return result;
}

nlohmann::json ReadJsonFile(const std::string& path) { return ParseJson(path, ReadFileToString(path)); }

void WriteJsonFile(const std::string& path, const nlohmann::json& value) {
  WriteFileAtomically(path, value.dump(2) + "\n");
}

void JsonCursor::Fail(const std::string& message) const {
  throw Error(source_, path_.empty() ? "(top level)" : path_, message);
}

void JsonCursor::Expect(bool ok, const char* what) const {
  if (!ok) Fail(std::string("expected ") + what + ", found " + std::string(value_->type_name()));
}

template <typename T>
T JsonCursor::Get() const {
  try {
    return value_->get<T>();
  } catch (const nlohmann::json::exception& e) {
    Fail(Reason(e));
  }
}

bool JsonCursor::Has(const std::string& key) const { return value_->is_object() && value_->contains(key); }

JsonCursor JsonCursor::operator[](const std::string& key) const {
  Expect(value_->is_object(), "an object");
  const auto it = value_->find(key);
  if (it == value_->end()) Fail("missing member '" + key + "'");
  return JsonCursor(*it, source_, path_.empty() ? key : path_ + "." + key);
}

JsonCursor JsonCursor::operator[](std::size_t index) const {
  Expect(value_->is_array(), "an array");
  if (index >= value_->size()) Fail("index " + std::to_string(index) + " out of range");
  return JsonCursor((*value_)[index], source_, path_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonCursor::Size() const {
  Expect(value_->is_array(), "an array");
  return value_->size();
}

double JsonCursor::Double() const {
  Expect(value_->is_number(), "a number");
  const double v = Get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

namespace {

template <typename T>
std::string IntegerExpectation(const char* what) {
  return std::string("expected ") + what + " in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
         std::to_string(std::numeric_limits<T>::max()) + "]";
}

}  // namespace

int JsonCursor::Int() const {
  Expect(value_->is_number(), "an integer");
  const std::optional<int> v = ExactInteger<int>(*value_);
  if (!v) Fail(IntegerExpectation<int>("an integer") + ", found " + value_->dump());
  return *v;
}

std::uint64_t JsonCursor::Uint64() const {
  Expect(value_->is_number(), "a non-negative integer");
  const std::optional<std::uint64_t> v = ExactInteger<std::uint64_t>(*value_);
  if (!v) Fail(IntegerExpectation<std::uint64_t>("an integer") + ", found " + value_->dump());
  return *v;
}

std::string JsonCursor::String() const {
  Expect(value_->is_string(), "a string");
  return Get<std::string>();
}

bool JsonCursor::Bool() const {
  Expect(value_->is_boolean(), "true or false");
  return Get<bool>();
}

Eigen::VectorXd JsonCursor::Vector(int expected_size) const {
  Expect(value_->is_array(), "an array of numbers");
  if (expected_size >= 0 && static_cast<int>(value_->size()) != expected_size) {
    Fail("expected " + std::to_string(expected_size) + " numbers, found " + std::to_string(value_->size()));
  }
  Eigen::VectorXd v(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) v[i] = (*this)[i].Double();
  return v;
}

Eigen::Matrix3d JsonCursor::Matrix3() const {
  Expect(value_->is_array() && value_->size() == 3, "a 3x3 matrix (three rows of three numbers)");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = (*this)[r].Vector(3).transpose();
  return m;
}

double JsonCursor::DoubleOr(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].Double() : fallback;
}

std::string JsonCursor::StringOr(const std::string& key, const std::string& fallback) const {
  return Has(key) ? (*this)[key].String() : fallback;
}

nlohmann::json ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json ToJson(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

}  // namespace mocap
