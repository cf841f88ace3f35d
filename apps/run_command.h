// apps/run_command.h — running `mocap <args...>` in-process through the command table, as `demo` and
// `pipeline` chain the stage commands a user would type (so that every stage's outputs and command line are
// the ones the user can re-run by hand).
#pragma once

#include <string>
#include <vector>

namespace mocap::apps {

// The command's exit code. The command line is echoed to stderr first ("$ mocap ..."). Exceptions of the
// command propagate (apps/exit_status.h turns them into messages and codes).
int RunCommand(const std::vector<std::string>& args);

// The command line as text ("mocap calibrate --wand ..."), for reports.
std::string CommandLine(const std::vector<std::string>& args);

}  // namespace mocap::apps
