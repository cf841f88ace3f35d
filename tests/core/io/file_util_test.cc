#include "core/io/file_util.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

TEST(FileUtil, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = testing::ScratchDir("atomic");
  const fs::path path = dir / "sub" / "out.txt";
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(ReadFileToString(path), "first\n");
  WriteFileAtomically(path, std::string(100000, 'x'));
  EXPECT_EQ(ReadFileToString(path), std::string(100000, 'x'));
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir / "sub")) entries += entry.exists();
  EXPECT_EQ(entries, 1);
}

TEST(FileUtil, AtomicWriteIntoAFileNamesThePath) {
  const fs::path dir = testing::ScratchDir("atomic-bad");
  WriteFileAtomically(dir / "plain", "x");
  try {
    WriteFileAtomically(dir / "plain" / "out.txt", "y");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr((dir / "plain" / "out.txt").string() + ": cannot open"));
  }
}

TEST(FileUtil, LineColumnCountsFromOne) {
  EXPECT_EQ(LineColumnOfOffset("ab\ncd", 0), "line 1, column 1");
  EXPECT_EQ(LineColumnOfOffset("ab\ncd", 4), "line 2, column 2");
}

}  // namespace
}  // namespace mocap
