// apps/run_command.cc — in process: parse the arguments with the command's own CLI11 setup, then run it;
// as a child: posix_spawn of /proc/self/exe with the log as its stdout and stderr.
#include "apps/run_command.h"

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include "apps/command.h"
#include "core/error.h"
#include "core/interrupt.h"

extern char** environ;

namespace mocap::apps {

namespace fs = std::filesystem;

std::string CommandLine(const std::vector<std::string>& args) {
  std::string line = "mocap";
  for (const std::string& a : args) line += " " + a;
  return line;
}

int RunCommand(const std::vector<std::string>& args) {
  std::cerr << "\n$ " << CommandLine(args) << "\n";
  for (const Command& command : Commands()) {
    if (args.front() != command.name) continue;
    CLI::App app(command.summary, command.name);
    const std::function<int()> action = command.setup(app);
    std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11 parses a reversed vector.
    app.parse(reversed);
    return action();
  }
  throw UsageError("no command '" + args.front() + "'");
}

namespace {

// The last "mocap <command>: ..." line of the log (apps/main.cc prints the error so), without the prefix.
std::string ErrorMessageInLog(const std::string& log_path, const std::string& command) {
  std::ifstream log(log_path);
  const std::string prefix = "mocap " + command + ": ";
  std::string line, message;
  while (std::getline(log, line))
    if (line.rfind(prefix, 0) == 0) message = line.substr(prefix.size());
  return message;
}

}  // namespace

JobOutcome RunCommandProcess(const std::vector<std::string>& args, const std::string& log_path) {
  MOCAP_CHECK(!args.empty(), "no command to run");
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(fs::path(log_path).parent_path());
  {
    std::ofstream log(log_path, std::ios::trunc);
    log << "$ " << CommandLine(args) << "\n";
    if (!log) throw Error(log_path, "", "cannot write the log");
  }
  std::error_code ec;
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw Error("/proc/self/exe", "", "cannot find this executable: " + ec.message());
  std::vector<std::string> argv_strings = {exe};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_APPEND, 0);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw Error(exe, "", std::string("cannot start: ") + std::strerror(spawned));
  const ChildProcessGuard interrupt_with_us(pid);  // An interrupt of this process reaches the child.
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw Error(exe, "", std::string("cannot wait for the child: ") + std::strerror(errno));
  }
  JobOutcome outcome;
  if (WIFEXITED(status)) {
    outcome.code = WEXITSTATUS(status);
    if (outcome.code != kExitSuccess) {
      outcome.message = ErrorMessageInLog(log_path, args.front());
      if (outcome.message.empty()) outcome.message = "exit " + std::to_string(outcome.code);
    }
  } else {
    outcome.code = kExitFailure;
    outcome.message = "killed by signal " + std::to_string(WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace mocap::apps
