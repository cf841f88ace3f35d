#include "core/io/motion_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/file_util.h"

namespace mocap {

namespace {

std::string SingleAsfBeside(const std::string& amc_path) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(amc_path).parent_path();
  if (dir.empty()) dir = ".";
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && LowerCaseExtension(entry.path()) == ".asf") {
      found.push_back(entry.path().string());
    }
  }
  if (found.size() != 1) {
    throw Error(amc_path, "",
                "needs its skeleton: " + std::to_string(found.size()) + " .asf files in " + dir.string() +
                    " (give the skeleton explicitly)");
  }
  return found[0];
}

}  // namespace

MotionFile ReadMotionFile(const std::string& path, const std::string& skeleton_path) {
  const std::string extension = LowerCaseExtension(path);
  if (extension == ".bvh") return ReadBvh(path);
  if (extension == ".asf") return ReadAsf(path);
  if (extension == ".amc")
    return ReadAsfAmc(skeleton_path.empty() ? SingleAsfBeside(path) : skeleton_path, path);
  throw Error(path, "", "unknown motion file type '" + extension + "' (expected .bvh, .amc or .asf)");
}

}  // namespace mocap
