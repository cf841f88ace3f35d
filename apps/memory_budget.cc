#include "apps/memory_budget.h"

#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "apps/exit_status.h"

namespace mocap::apps {

std::int64_t ParseMemorySize(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  for (const auto& [prefix, s] : {std::pair{"K", 1024.0},
                                  {"M", 1024.0 * 1024},
                                  {"G", 1024.0 * 1024 * 1024},
                                  {"T", 1024.0 * 1024 * 1024 * 1024}}) {
    if (unit == prefix || unit == std::string(prefix) + "B" || unit == std::string(prefix) + "IB") scale = s;
  }
  const double bytes = value * scale;
  if (used == 0 || scale == 0 || !std::isfinite(bytes) || bytes < 1024.0 * 1024 || bytes > 9e18) {
    throw UsageError(option + ": expected a size of at least 1 MiB such as 2G, 500M or 1.5GiB, got '" + text +
                     "'");
  }
  return static_cast<std::int64_t>(bytes);
}

std::int64_t DefaultMemoryBudget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::int64_t{4} << 30;
  return static_cast<std::int64_t>(pages) * page / 2;
}

std::string FormatBytes(std::int64_t bytes) {
  std::ostringstream out;
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) v /= 1024, ++u;
  if (u == 0) {
    out << bytes << " B";
  } else {
    out << std::fixed << std::setprecision(v < 10 ? 2 : 1) << v << " " << units[u];
  }
  return out.str();
}

}  // namespace mocap::apps
