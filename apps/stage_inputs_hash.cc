#include "apps/stage_inputs_hash.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>

#include "core/io/file_util.h"

namespace mocap::apps {
namespace {

namespace fs = std::filesystem;

class Fnv1a {
 public:
  void Add(std::string_view bytes) {
    for (unsigned char c : bytes) hash_ = (hash_ ^ c) * 0x100000001b3ULL;
    // A separator, so that ("ab", "c") and ("a", "bc") differ.
    hash_ = (hash_ ^ 0xffU) * 0x100000001b3ULL;
  }
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string StageInputsHash(const std::vector<std::string>& args) {
  Fnv1a hash;
  hash.Add(MOCAP_VERSION);
  for (std::size_t i = 0; i < args.size(); ++i) {
    hash.Add(args[i]);
    if (args[i] == "--out") {
      ++i;
      continue;
    }
    std::error_code ec;
    const fs::path path(args[i]);
    if (fs::is_regular_file(path, ec)) {
      hash.Add(ReadFileToString(path));
    } else if (fs::is_directory(path, ec)) {
      std::vector<fs::path> files;
      for (const fs::directory_entry& e : fs::recursive_directory_iterator(path)) {
        if (e.is_regular_file()) files.push_back(fs::relative(e.path(), path));
      }
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        hash.Add(f.string());
        hash.Add(ReadFileToString(path / f));
      }
    }
  }
  return hash.Hex();
}

}  // namespace mocap::apps
