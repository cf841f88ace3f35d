#include "core/io/c3d_parameters.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"

namespace mocap {

namespace {

bool SameName(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) == std::toupper(static_cast<unsigned char>(y));
         });
}

std::string TrimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

}  // namespace

const char* C3dParameterTypeName(C3dParameterType type) {
  switch (type) {
    case C3dParameterType::kChar:
      return "char";
    case C3dParameterType::kByte:
      return "byte";
    case C3dParameterType::kInt16:
      return "int16";
    case C3dParameterType::kFloat:
      return "float";
  }
  return "?";
}

int C3dParameter::NumElements() const {
  int n = 1;
  for (int d : dimensions) n *= d;
  return n;
}

std::vector<std::string> C3dParameter::Strings() const {
  std::vector<std::string> out;
  if (type != C3dParameterType::kChar) return out;
  if (dimensions.size() <= 1) {
    out.push_back(TrimRight(chars));
    return out;
  }
  const std::size_t length = dimensions[0];
  if (length == 0) return out;
  for (std::size_t start = 0; start + length <= chars.size(); start += length) {
    out.push_back(TrimRight(chars.substr(start, length)));
  }
  return out;
}

C3dParameter C3dParameter::Int16(std::string name, const std::vector<int>& values, std::string description) {
  C3dParameter p;
  p.name = std::move(name);
  p.description = std::move(description);
  p.type = C3dParameterType::kInt16;
  p.dimensions = {static_cast<int>(values.size())};
  p.numbers.assign(values.begin(), values.end());
  return p;
}

C3dParameter C3dParameter::Int16Scalar(std::string name, int value, std::string description) {
  C3dParameter p = Int16(std::move(name), {value}, std::move(description));
  p.dimensions.clear();
  return p;
}

C3dParameter C3dParameter::Float(std::string name, const std::vector<double>& values,
                                 std::string description) {
  C3dParameter p;
  p.name = std::move(name);
  p.description = std::move(description);
  p.type = C3dParameterType::kFloat;
  p.dimensions = {static_cast<int>(values.size())};
  p.numbers = values;
  return p;
}

C3dParameter C3dParameter::FloatScalar(std::string name, double value, std::string description) {
  C3dParameter p = Float(std::move(name), {value}, std::move(description));
  p.dimensions.clear();
  return p;
}

C3dParameter C3dParameter::Strings(std::string name, const std::vector<std::string>& values, int min_length,
                                   std::string description) {
  C3dParameter p;
  p.name = std::move(name);
  p.description = std::move(description);
  p.type = C3dParameterType::kChar;
  std::size_t length = std::max(min_length, 1);
  for (const std::string& v : values) length = std::max(length, v.size());
  MOCAP_CHECK(length <= 255 && values.size() <= 255, "C3D char parameter '" << p.name << "' too large");
  p.dimensions = {static_cast<int>(length), static_cast<int>(values.size())};
  for (const std::string& v : values) p.chars += v + std::string(length - v.size(), ' ');
  return p;
}

const C3dParameter* C3dGroup::Find(const std::string& parameter) const {
  for (const C3dParameter& p : parameters) {
    if (SameName(p.name, parameter)) return &p;
  }
  return nullptr;
}

const C3dGroup* C3dParameterTree::FindGroup(const std::string& group) const {
  for (const C3dGroup& g : groups) {
    if (SameName(g.name, group)) return &g;
  }
  return nullptr;
}

const C3dParameter* C3dParameterTree::Find(const std::string& group, const std::string& parameter) const {
  const C3dGroup* g = FindGroup(group);
  return g ? g->Find(parameter) : nullptr;
}

void C3dParameterTree::Set(const std::string& group, C3dParameter parameter) {
  C3dGroup* g = const_cast<C3dGroup*>(FindGroup(group));
  if (!g) {
    groups.push_back({group, "", false, {}});
    g = &groups.back();
  }
  for (C3dParameter& p : g->parameters) {
    if (SameName(p.name, parameter.name)) {
      if (parameter.description.empty()) parameter.description = p.description;
      p = std::move(parameter);
      return;
    }
  }
  g->parameters.push_back(std::move(parameter));
}

void C3dParameterTree::Remove(const std::string& group, const std::string& parameter) {
  C3dGroup* g = const_cast<C3dGroup*>(FindGroup(group));
  if (!g) return;
  std::erase_if(g->parameters, [&](const C3dParameter& p) { return SameName(p.name, parameter); });
}

int C3dParameterTree::NumParameters() const {
  int n = 0;
  for (const C3dGroup& g : groups) n += static_cast<int>(g.parameters.size());
  return n;
}

std::optional<double> C3dParameterTree::Number(const std::string& group, const std::string& parameter,
                                               int index) const {
  const C3dParameter* p = Find(group, parameter);
  if (!p || p->type == C3dParameterType::kChar || index < 0 || index >= static_cast<int>(p->numbers.size())) {
    return std::nullopt;
  }
  return p->numbers[index];
}

std::vector<double> C3dParameterTree::Numbers(const std::string& group, const std::string& parameter) const {
  const C3dParameter* p = Find(group, parameter);
  if (!p || p->type == C3dParameterType::kChar) return {};
  return p->numbers;
}

std::vector<std::string> C3dParameterTree::Strings(const std::string& group,
                                                   const std::string& parameter) const {
  const C3dParameter* p = Find(group, parameter);
  return p ? p->Strings() : std::vector<std::string>{};
}

std::optional<std::string> C3dParameterTree::String(const std::string& group,
                                                    const std::string& parameter) const {
  const std::vector<std::string> s = Strings(group, parameter);
  if (s.empty()) return std::nullopt;
  return s.front();
}

}  // namespace mocap
