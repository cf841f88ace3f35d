// tests/apps/run_mocap.h — running the built `mocap` binary from a command test.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include "tests/testing/test_data.h"

namespace mocap::testing {

// The whole content of a file ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `mocap ARGS` in folder `cwd` (relative paths in ARGS are relative to it); returns the exit status,
// stdout and stderr together in *output.
inline int RunMocap(const std::filesystem::path& cwd, const std::string& args, std::string* output) {
  const std::filesystem::path log = cwd / "output.txt";
  const std::string command = "cd '" + cwd.string() + "' && " + std::string(MOCAP_BINARY_DIR) +
                              "/bin/mocap " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  *output = ReadFile(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The same in the test's working folder; the output goes through the test's scratch folder "log".
inline int RunMocap(const std::string& args, std::string* output) {
  const std::filesystem::path log = ScratchDir("log") / "output.txt";
  const std::string command =
      std::string(MOCAP_BINARY_DIR) + "/bin/mocap " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  *output = ReadFile(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace mocap::testing
