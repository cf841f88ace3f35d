// mocap — optical motion capture from raw camera data to compared motions. `mocap --help` lists the commands.
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/exit_status.h"
#include "core/data_dir.h"
#include "core/interrupt.h"

int main(int argc, char** argv) {
  using namespace mocap::apps;
  mocap::InstallInterruptHandler();
  CLI::App app("mocap " MOCAP_VERSION
               " — optical motion capture: calibration, reconstruction, inverse kinematics "
               "and motion comparison",
               "mocap");
  // The version, and the data folder that built-in scenarios read (core/data_dir.h).
  app.set_version_flag("--version", [] {
    std::string data;
    try {
      data = mocap::DataDir().string();
    } catch (const std::exception& e) {
      data = std::string("not found: ") + e.what();
    }
    return "mocap " MOCAP_VERSION "\ndata: " + data;
  });
  app.require_subcommand(1);
  app.fallthrough(false);
  std::function<int()> action;
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (const Command& command : Commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    actions.emplace_back(sub, command.setup(*sub));
  }
  const auto is_command = [](const char* name) {
    for (const Command& command : Commands()) {
      if (std::string(command.name) == name) return true;
    }
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::cerr << "mocap: unknown command '" << argv[1] << "'; `mocap --help` lists the commands\n";
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitSuccess : kExitUsage;
  }
  for (auto& [sub, run] : actions) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (...) {
      const ExitStatus status = ExitStatusFor(std::current_exception());
      std::cerr << "mocap " << sub->get_name() << ": " << status.message << "\n";
      return status.code;
    }
  }
  return kExitUsage;
}
