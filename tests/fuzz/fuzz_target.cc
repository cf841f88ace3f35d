// The libFuzzer target of one reader: MOCAP_FUZZ_ENTRY names its entry in tests/fuzz/reader_entry.h. A reader
// that succeeds or throws mocap::Error passes; any other exception is printed with its type and aborts, so
// that libFuzzer keeps the input as a crash. Without a -max_len flag the binary runs with its entry's.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "tests/fuzz/reader_entry.h"

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  for (int i = 1; i < *argc; ++i) {
    if (std::string_view((*argv)[i]).starts_with("-max_len=")) return 0;
  }
  // libFuzzer keeps using argv after this call: the new array and its strings live as long as the process.
  static std::string max_len_flag =
      "-max_len=" + std::to_string(mocap::fuzz::FindReaderEntry(MOCAP_FUZZ_ENTRY).max_len_bytes);
  static std::vector<char*> args;
  args.assign(*argv, *argv + *argc);
  args.insert(args.begin() + 1, max_len_flag.data());
  args.push_back(nullptr);
  *argc = static_cast<int>(args.size()) - 1;
  *argv = args.data();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mocap::fuzz::ReaderEntry& entry = mocap::fuzz::FindReaderEntry(MOCAP_FUZZ_ENTRY);
  try {
    mocap::fuzz::ReadAcceptsOrRejects(entry, std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_%s: the reader threw %s (not mocap::Error): %s\n", entry.name,
                 typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}
