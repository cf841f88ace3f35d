// tests/fuzz/reader_entry.h — every file reader as a function of bytes, for the libFuzzer targets
// (tests/fuzz/fuzz_target.cc, one binary fuzz_<name> per entry) and for the replay of the regression inputs in
// the normal test suite (tests/apps/fuzz_regressions_test.cc).
//
// An entry writes the bytes to one or more files in a scratch folder and calls the reader on them, as a user's
// file would reach it. Readers that take several files (ASF + AMC, take.json + obs.csv, angles.csv +
// root.csv, OpenPose's per-frame files) get them from one input split at its NUL bytes: part 0 is the first
// file, part 1 the second (an input without a NUL byte gives an empty second file), and so on.
//
// The contract under test (guide, section 6): a reader either succeeds or throws mocap::Error. Any other
// exception, a sanitizer report, a hang or an allocation beyond the fuzzer's memory limit is a bug in the
// reader.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

namespace mocap::fuzz {

struct ReaderEntry {
  const char* name;           // "c3d": binary fuzz_c3d, inputs in tests/fuzz/{corpus,regressions}/c3d/.
  const char* what;           // The reader and the file(s) it reads, for listings.
  std::size_t max_len_bytes;  // libFuzzer's -max_len for the format.
  // Writes `bytes` into `scratch_dir` (an existing, empty-or-reused folder) and calls the reader. Throws
  // whatever the reader throws.
  void (*read)(std::string_view bytes, const std::filesystem::path& scratch_dir);
};

// Every reader, in a fixed order.
std::span<const ReaderEntry> ReaderEntries();

// The entry called `name`; throws std::invalid_argument listing the names for an unknown one.
const ReaderEntry& FindReaderEntry(std::string_view name);

// A folder for this process's scratch files (under /dev/shm when it exists, else the system's temporary
// folder), created on the first call and removed at exit.
const std::filesystem::path& ScratchDir();

// Runs the entry on `bytes`. Returns true when the reader succeeded and false when it threw mocap::Error
// (both correct outcomes for any input); anything else the reader throws passes through.
bool ReadAcceptsOrRejects(const ReaderEntry& entry, std::string_view bytes);

}  // namespace mocap::fuzz
