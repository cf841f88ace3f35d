#include "core/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

// Sets MOCAP_DATA_DIR for one test and restores it after.
class ScopedDataDir {
 public:
  explicit ScopedDataDir(const std::string& value) {
    if (const char* old = std::getenv("MOCAP_DATA_DIR")) old_ = old;
    ::setenv("MOCAP_DATA_DIR", value.c_str(), 1);
  }
  ~ScopedDataDir() {
    if (old_.empty()) {
      ::unsetenv("MOCAP_DATA_DIR");
    } else {
      ::setenv("MOCAP_DATA_DIR", old_.c_str(), 1);
    }
  }

 private:
  std::string old_;
};

TEST(DataDir, TheBuildTreeFindsTheModels) {
  const ScopedDataDir unset("");
  EXPECT_TRUE(fs::exists(DataDir() / "models" / "fullbody.json")) << DataDir();
}

TEST(DataDir, TheEnvironmentComesFirst) {
  const fs::path dir = testing::ScratchDir("data");
  const ScopedDataDir set(dir.string());
  EXPECT_EQ(DataDir(), dir);
}

TEST(DataDir, AWrongEnvironmentIsAnError) {
  const ScopedDataDir set("/nonexistent/mocap-data");
  try {
    DataDir();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("MOCAP_DATA_DIR: '/nonexistent/mocap-data' is not a folder"));
  }
}

}  // namespace
}  // namespace mocap
