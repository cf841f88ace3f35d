#include "core/io/c3d_codec.h"

#include <cctype>

namespace mocap::c3d {

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

double UnitToMetres(const std::string& units, bool* known) {
  std::string u;
  for (char c : units) {
    if (!std::isspace(static_cast<unsigned char>(c)))
      u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  *known = true;
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "m") return 1;
  *known = false;
  return 1e-3;
}

std::vector<std::string> AllStrings(const C3dParameterTree& tree, const std::string& group,
                                    const std::string& name) {
  std::vector<std::string> out = tree.Strings(group, name);
  for (int k = 2; tree.Find(group, name + std::to_string(k)); ++k) {
    const auto more = tree.Strings(group, name + std::to_string(k));
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

std::optional<long long> WordAsUnsigned(double w) {
  if (!std::isfinite(w) || w != std::floor(w) || w < -32768 || w > 65535) return std::nullopt;
  const long long n = static_cast<long long>(w);
  return n < 0 ? n + 65536 : n;
}

}  // namespace mocap::c3d

namespace mocap {

const char* C3dProcessorName(C3dProcessor processor) {
  switch (processor) {
    case C3dProcessor::kIntel:
      return "Intel";
    case C3dProcessor::kDec:
      return "DEC";
    case C3dProcessor::kMips:
      return "SGI/MIPS";
  }
  return "?";
}

}  // namespace mocap
