#include "core/io/motion_database.h"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap {
namespace fs = std::filesystem;

fs::path FindAmcSkeleton(const fs::path& amc, const std::vector<fs::path>& folders) {
  const std::string name = amc.stem().string();
  for (const fs::path& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    fs::path best;
    std::size_t best_length = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
      if (!e.is_regular_file(ec) || LowerCaseExtension(e.path()) != ".asf") continue;
      const std::string stem = e.path().stem().string();
      if (stem.empty() || stem.size() > name.size() || name.compare(0, stem.size(), stem) != 0) continue;
      if (stem.size() < name.size() && std::isalnum(static_cast<unsigned char>(name[stem.size()]))) continue;
      if (stem.size() > best_length || (stem.size() == best_length && e.path() < best))
        best = e.path(), best_length = stem.size();
    }
    if (!best.empty()) return best;
  }
  return {};
}

std::vector<MotionDatabaseEntry> ListMotionDatabase(const fs::path& folder, const fs::path& extra_skeletons) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw Error(folder.string() + ": not a folder (a motion database is a folder of motion files)");
  std::vector<MotionDatabaseEntry> entries;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw Error(folder.string() + ": cannot list it: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw Error(folder.string() + ": cannot list it: " + ec.message());
    if (!it->is_regular_file(ec)) continue;
    const fs::path& p = it->path();
    const std::string ext = LowerCaseExtension(p);
    const bool ik_output = p.filename() == "angles.csv" && fs::exists(p.parent_path() / "root.csv", ec);
    if (ext != ".bvh" && ext != ".amc" && !ik_output) continue;
    MotionDatabaseEntry e;
    e.path = p;
    e.relative = fs::relative(p, folder, ec).generic_string();
    if (ext == ".amc") {
      std::vector<fs::path> places = {p.parent_path()};
      for (fs::path up = p.parent_path();; up = up.parent_path()) {
        places.push_back(up / "skeletons");
        if (fs::equivalent(up, folder, ec) || up == up.parent_path()) break;
      }
      if (!extra_skeletons.empty()) places.push_back(extra_skeletons);
      e.skeleton = FindAmcSkeleton(p, places);
      if (e.skeleton.empty())
        for (const fs::path& place : places)
          e.skeleton_searched += (e.skeleton_searched.empty() ? "" : ", ") + place.string();
    }
    entries.push_back(std::move(e));
  }
  std::sort(entries.begin(), entries.end(), [](const MotionDatabaseEntry& a, const MotionDatabaseEntry& b) {
    return a.relative < b.relative;
  });
  return entries;
}

void RequireSkeleton(const MotionDatabaseEntry& entry) {
  if (LowerCaseExtension(entry.path) == ".amc" && entry.skeleton.empty())
    throw Error(entry.path.string(), "",
                "no ASF skeleton whose name is a prefix of it (searched " + entry.skeleton_searched +
                    "; give --skeletons DIR)");
}

}  // namespace mocap
