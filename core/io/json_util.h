// core/io/json_util.h — reading JSON files with errors that name the file and the place: syntax errors give
// the line and column, semantic errors the JSON path of the offending value (e.g. "cameras[2].fx_px").
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace mocap {

// Parses a file. Throws mocap::Error("PATH:line L, column C: invalid JSON: ...") on any error of nlohmann's
// parser: a syntax error, a number that overflows a double (1e400), invalid UTF-8 in a string.
nlohmann::json ReadJsonFile(const std::string& path);
nlohmann::json ParseJson(const std::string& source_name, const std::string& text);

// The value as an integer of type T when it is a JSON integer that T holds exactly, else std::nullopt: a
// number with a fraction or exponent (1.5, 1e2), an integer beyond 64 bits (which nlohmann keeps as a
// double), a negative value for an unsigned T, or a value outside T's range. Never a wrapped number.
template <typename T>
std::optional<T> ExactInteger(const nlohmann::json& value) {
  static_assert(std::is_integral_v<T>);
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
    return static_cast<T>(v);
  }
  if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (!std::in_range<T>(v)) return std::nullopt;
    return static_cast<T>(v);
  }
  return std::nullopt;
}
// Serialises with two-space indentation and writes atomically.
void WriteJsonFile(const std::string& path, const nlohmann::json& value);

// A cursor on a JSON value that knows its file and path, for readers.
class JsonCursor {
 public:
  JsonCursor(const nlohmann::json& value, std::string source, std::string path = "")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  bool Has(const std::string& key) const;
  JsonCursor operator[](const std::string& key) const;  // Required member of an object.
  JsonCursor operator[](std::size_t index) const;       // Element of an array.
  std::size_t Size() const;                             // Array length (throws unless an array).

  double Double() const;         // Finite number.
  int Int() const;               // Integer that an int holds exactly (ExactInteger).
  std::uint64_t Uint64() const;  // Non-negative integer below 2^64 (ExactInteger).
  std::string String() const;
  bool Bool() const;
  Eigen::VectorXd Vector(int expected_size = -1) const;  // Array of finite numbers.
  Eigen::Vector3d Vector3() const { return Vector(3); }
  Eigen::Matrix3d Matrix3() const;                                 // [[r00, r01, r02], [...], [...]].
  double DoubleOr(const std::string& key, double fallback) const;  // Optional member.
  std::string StringOr(const std::string& key, const std::string& fallback) const;

  // Throws mocap::Error("SOURCE:PATH: message"), PATH "(top level)" at the root.
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  void Expect(bool ok, const char* what) const;
  template <typename T>
  T Get() const;  // nlohmann's get<T>(), its exceptions reported with the path.
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

nlohmann::json ToJson(const Eigen::Vector3d& v);
nlohmann::json ToJson(const Eigen::Matrix3d& m);

}  // namespace mocap
