#include "core/io/json_util.h"

#include <cmath>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap {

nlohmann::json ParseJson(const std::string& source_name, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    std::string reason = e.what();
    if (auto p = reason.find("parse error"); p != std::string::npos) reason = reason.substr(p);
    throw Error(source_name, LineColumnOfOffset(text, byte), "invalid JSON: " + reason);
  }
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
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

int JsonCursor::Int() const {
  Expect(value_->is_number_integer(), "an integer");
  const auto v = value_->get<long long>();
  if (v < INT32_MIN || v > INT32_MAX) Fail("integer out of range");
  return static_cast<int>(v);
}

std::string JsonCursor::String() const {
  Expect(value_->is_string(), "a string");
  return value_->get<std::string>();
}

bool JsonCursor::Bool() const {
  Expect(value_->is_boolean(), "true or false");
  return value_->get<bool>();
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
