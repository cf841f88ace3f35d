#include "core/data_dir.h"

#include <cstdlib>
#include <string>
#include <system_error>

#include "core/error.h"

namespace mocap {

namespace fs = std::filesystem;

namespace {

bool IsFolder(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

}  // namespace

fs::path DataDir() {
  if (const char* env = std::getenv("MOCAP_DATA_DIR"); env && *env) {
    if (!IsFolder(env)) throw Error("MOCAP_DATA_DIR", "", std::string("'") + env + "' is not a folder");
    return env;
  }
  std::string looked = "$MOCAP_DATA_DIR (not set)";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "mocap";
    if (IsFolder(installed)) return installed;
    looked += ", " + installed.string();
  }
  const fs::path source_data = fs::path(MOCAP_SOURCE_DIR) / "data";
  if (IsFolder(source_data)) return source_data;
  looked += ", " + source_data.string();
  throw Error("mocap data", "",
              "cannot find the folder with mocap's models and marker sets (looked in " + looked +
                  "); set MOCAP_DATA_DIR");
}

std::optional<fs::path> SourceTreeDir() {
  const fs::path source(MOCAP_SOURCE_DIR);
  if (IsFolder(source)) return source;
  return std::nullopt;
}

}  // namespace mocap
