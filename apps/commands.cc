#include "apps/command.h"

namespace mocap::apps {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      InfoCommand(),
      ConvertCommand(),
      SimulateCommand(),
      CalibrateCommand(),
      CompareCommand(),
      SelfsimCommand(),
      BenchCommand(),
      DemoCommand(),
      ImportCalibCommand(),
      ExportCalibCommand(),
      ImportKeypointsCommand(),
      ReconstructCommand(),
      DetectCommand(),
      CalibrateSubjectCommand(),
      IkCommand(),
      PipelineCommand(),
      ValidateCommand(),
      ReportCommand(),
      ImportModelCommand(),
      ViewCommand(),
      IndexCommand(),
      TemplatesCommand(),
      AllpairsCommand(),
  };
  return commands;
}

}  // namespace mocap::apps
