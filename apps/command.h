// apps/command.h — the command table: every `mocap <command>` registers here, in one place (commands.cc).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace mocap::apps {

// Exit codes (guide, section 5).
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;  // Bad input file, or a stage that could not produce a usable result.
inline constexpr int kExitUsage = 2;

struct Command {
  const char* name;
  const char* summary;
  // Adds the command's options to `app` and returns the action to run once parsing succeeded. The action
  // returns an exit code; it may throw mocap::Error (exit 1) or std::invalid_argument (exit 2).
  std::function<std::function<int()>(CLI::App& app)> setup;
};

// Every command, in the order `mocap --help` lists them.
const std::vector<Command>& Commands();

// One factory per command, defined in the command's own file (apps/<name>_command.cc).
Command InfoCommand();
Command ConvertCommand();
Command SimulateCommand();
Command CalibrateCommand();
Command CompareCommand();
Command SelfsimCommand();
Command BenchCommand();
Command DemoCommand();

}  // namespace mocap::apps
