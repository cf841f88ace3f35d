#include "tests/testing/test_data.h"

#include <cstdlib>

#include "core/io/model_json.h"

namespace mocap::testing {

std::filesystem::path SourceRoot() {
  if (const char* env = std::getenv("MOCAP_SOURCE_DIR")) return env;
  return MOCAP_SOURCE_DIR;
}

std::filesystem::path TestDataRoot() {
  if (const char* env = std::getenv("MOCAP_TEST_DATA"); env && *env) return env;
  return SourceRoot().parent_path() / "shared" / "data";
}

KinematicModel FullBody() { return ReadModelJson((SourceRoot() / "data/models/fullbody.json").string()); }

std::filesystem::path ScratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  const std::filesystem::path dir = std::filesystem::path(MOCAP_BINARY_DIR) / "test-scratch" / test / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mocap::testing
