// The fuzz targets' inputs in the normal test suite (tests/fuzz/reader_entry.h): every committed seed reads
// (so a target reaches its parser past the first check), and every input that once crashed a reader is now
// read or rejected with mocap::Error.
#include <algorithm>
#include <filesystem>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "tests/fuzz/reader_entry.h"

namespace mocap::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> FuzzInputFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& item : fs::directory_iterator(dir)) {
      if (item.is_regular_file()) files.push_back(item.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "read", "rejected: MESSAGE" or "threw TYPE: MESSAGE" (the last one a reader bug).
std::string FuzzOutcomeOf(const ReaderEntry& entry, const fs::path& file) {
  const std::string bytes = ReadFileToString(file);
  try {
    entry.read(bytes, ScratchDir());
    return "read";
  } catch (const Error& e) {
    return std::string("rejected: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("threw ") + typeid(e).name() + ": " + e.what();
  }
}

const fs::path kFuzzDir = fs::path(MOCAP_SOURCE_DIR) / "tests" / "fuzz";

class FuzzInputs : public ::testing::TestWithParam<const ReaderEntry*> {};

TEST_P(FuzzInputs, SeedsReadAndRegressionInputsAreReadOrRejected) {
  const ReaderEntry& entry = *GetParam();
  const std::vector<fs::path> seeds = FuzzInputFiles(kFuzzDir / "corpus" / entry.name);
  EXPECT_FALSE(seeds.empty()) << "no seeds in tests/fuzz/corpus/" << entry.name;
  for (const fs::path& seed : seeds) {
    EXPECT_EQ(FuzzOutcomeOf(entry, seed), "read") << seed;
    EXPECT_LE(fs::file_size(seed), entry.max_len_bytes) << seed << " is longer than the fuzzer's -max_len";
  }
  for (const fs::path& input : FuzzInputFiles(kFuzzDir / "regressions" / entry.name)) {
    const std::string outcome = FuzzOutcomeOf(entry, input);
    EXPECT_TRUE(outcome == "read" || outcome.starts_with("rejected: ")) << input << ": " << outcome;
  }
}

std::vector<const ReaderEntry*> AllReaderEntries() {
  std::vector<const ReaderEntry*> entries;
  for (const ReaderEntry& entry : ReaderEntries()) entries.push_back(&entry);
  return entries;
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzInputs, ::testing::ValuesIn(AllReaderEntries()),
                         [](const ::testing::TestParamInfo<const ReaderEntry*>& param_info) {
                           return std::string(param_info.param->name);
                         });

}  // namespace
}  // namespace mocap::fuzz
