#include "core/units.h"

#include <cctype>
#include <string>

namespace mocap {

std::optional<double> MetresPerUnit(std::string_view unit) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!unit.empty() && is_space(unit.front())) unit.remove_prefix(1);
  while (!unit.empty() && is_space(unit.back())) unit.remove_suffix(1);
  std::string name;
  for (char c : unit) name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  struct Unit {
    const char* name;
    double metres;
  };
  static constexpr Unit kUnits[] = {{"mm", 1e-3}, {"cm", 1e-2},   {"dm", 0.1},
                                    {"m", 1},     {"in", 0.0254}, {"ft", 0.3048}};
  for (const Unit& known : kUnits) {
    if (name == known.name) return known.metres;
  }
  return std::nullopt;
}

}  // namespace mocap
