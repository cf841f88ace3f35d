// apps/run_command.cc — parse the arguments with the command's own CLI11 setup, then run it.
#include "apps/run_command.h"

#include <iostream>

#include "apps/command.h"

namespace mocap::apps {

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

}  // namespace mocap::apps
