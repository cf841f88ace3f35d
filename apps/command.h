// apps/command.h — the command table: every `mocap <command>` registers here, in one place (commands.cc).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/exit_status.h"

namespace mocap::apps {

struct Command {
  const char* name;
  const char* summary;
  // Adds the command's options to `app` and returns the action to run once parsing succeeded. The action
  // returns an exit code; it may throw (apps/exit_status.h maps the exception to a message and exit code).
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
Command ImportCalibCommand();
Command ExportCalibCommand();
Command ImportKeypointsCommand();
Command ReconstructCommand();
Command DetectCommand();
Command CalibrateSubjectCommand();
Command IkCommand();
Command ReportCommand();
Command PipelineCommand();
Command ValidateCommand();
Command ImportModelCommand();
Command ViewCommand();
Command IndexCommand();
Command TemplatesCommand();
Command AllpairsCommand();

}  // namespace mocap::apps
