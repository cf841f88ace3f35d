// core/io/c3d_parameters.h — the parameter section of a C3D file as a generic tree (groups -> parameters),
// kept whole so that a file read and written again loses nothing (C3D user guide, "The parameter section").
//
// Every parameter has a type (char, byte, int16, float), up to 7 dimensions (each 0-255, first varying
// fastest, as in Fortran) and its values. Values are held decoded, independent of the file's processor:
// numbers as doubles (int16, byte and float values are all exact in a double, so writing them back restores
// the same bits; bytes are read unsigned 0-255), characters as a string. Names are matched
// case-insensitively, as C3D readers do.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mocap {

enum class C3dParameterType { kChar = -1, kByte = 1, kInt16 = 2, kFloat = 4 };

const char* C3dParameterTypeName(C3dParameterType type);  // "char", "byte", "int16", "float".

struct C3dParameter {
  std::string name;
  std::string description;
  bool locked = false;  // The file's "locked" flag (negative name length).
  C3dParameterType type = C3dParameterType::kInt16;
  std::vector<int> dimensions;  // Empty: a scalar (one value).
  std::vector<double> numbers;  // Numeric types: product(dimensions) values.
  std::string chars;            // kChar: product(dimensions) characters.

  int NumElements() const;  // Product of the dimensions (1 for a scalar).
  // kChar: the strings of length dimensions[0] (one per remaining element), trailing spaces and NULs removed.
  // A scalar or 1-D char parameter gives one string.
  std::vector<std::string> Strings() const;

  static C3dParameter Int16(std::string name, const std::vector<int>& values, std::string description = "");
  static C3dParameter Int16Scalar(std::string name, int value, std::string description = "");
  static C3dParameter Float(std::string name, const std::vector<double>& values,
                            std::string description = "");
  static C3dParameter FloatScalar(std::string name, double value, std::string description = "");
  // A 2-D char parameter, every string padded with spaces to the longest (at least min_length).
  static C3dParameter Strings(std::string name, const std::vector<std::string>& values, int min_length = 1,
                              std::string description = "");
};

struct C3dGroup {
  std::string name;
  std::string description;
  bool locked = false;
  std::vector<C3dParameter> parameters;
  const C3dParameter* Find(const std::string& parameter) const;
};

struct C3dParameterTree {
  std::vector<C3dGroup> groups;

  const C3dGroup* FindGroup(const std::string& group) const;
  const C3dParameter* Find(const std::string& group, const std::string& parameter) const;
  // Replaces (keeping its position) or appends the parameter; creates the group when absent.
  void Set(const std::string& group, C3dParameter parameter);
  void Remove(const std::string& group, const std::string& parameter);
  int NumParameters() const;

  // Typed look-ups: std::nullopt when absent, empty or of the wrong kind.
  std::optional<double> Number(const std::string& group, const std::string& parameter, int index = 0) const;
  std::vector<double> Numbers(const std::string& group, const std::string& parameter) const;
  std::vector<std::string> Strings(const std::string& group, const std::string& parameter) const;
  std::optional<std::string> String(const std::string& group, const std::string& parameter) const;
};

}  // namespace mocap
