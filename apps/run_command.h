// apps/run_command.h — running `mocap <args...>` through the command table, as `demo` and `pipeline` chain
// the stage commands a user would type (so that every stage's outputs and command line are the ones the user
// can re-run by hand): in this process, or as a child process of this binary with its console output in a log
// file, so that stages can run side by side without sharing stdout, stderr or any process-wide state.
#pragma once

#include <string>
#include <vector>

#include "core/job_graph.h"

namespace mocap::apps {

// The command's exit code. The command line is echoed to stderr first ("$ mocap ..."). Exceptions of the
// command propagate (apps/exit_status.h turns them into messages and codes).
int RunCommand(const std::vector<std::string>& args);

// Runs `mocap <args...>` as a child process of this executable (/proc/self/exe), stdin from /dev/null,
// stdout and stderr into log_path (which starts with the "$ mocap ..." line), and waits for it. The outcome's
// message is empty on success, else the command's own error message (main's "mocap <command>: ..." line,
// without that prefix), "exit N" or "killed by signal N". Throws mocap::Error when the log cannot be written
// or the process cannot be started. Safe to call from several threads at once.
JobOutcome RunCommandProcess(const std::vector<std::string>& args, const std::string& log_path);

// The command line as text ("mocap calibrate --wand ..."), for reports.
std::string CommandLine(const std::vector<std::string>& args);

}  // namespace mocap::apps
