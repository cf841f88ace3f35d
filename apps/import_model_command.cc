// mocap import-model FILE.osim [--marker-set MarkerSet.xml] [--ik-setup Setup_IK.xml] --out model.json: an
// OpenSim 4 model into our mocap-model/1 file (core/io/osim.h says how it maps).
// --marker-set: an OpenSim marker-set file whose markers replace the model's (the generic gait2354 has none).
// --ik-setup: an IK setup whose IKMarkerTask weights go to the markers (a marker without a task: weight 0) and
//             whose applied IKCoordinateTasks go to the model's "coordinate_tasks" (core/io/model_json.h).
// A joint kind or function the importer does not read is an error naming the joint (exit 1).
#include <iostream>

#include "apps/command.h"
#include "core/io/model_json.h"
#include "core/io/osim.h"

namespace mocap::apps {

namespace {

struct ImportModelOptions {
  std::string input, output, marker_set, ik_setup;
};

int ImportModel(const ImportModelOptions& o) {
  KinematicModel model = ReadOsimModel(o.input);
  if (!o.marker_set.empty()) model = ApplyOsimMarkerSet(model, o.marker_set);
  if (!o.ik_setup.empty()) model = ApplyOsimIkSetup(model, o.ik_setup);
  WriteModelJson(o.output, model);
  int weighted = 0;
  for (const Marker& m : model.markers()) weighted += m.weight > 0;
  std::cout << "wrote " << o.output << ": model '" << model.Name() << "', " << model.NumJoints()
            << " segments, " << model.CoordinateNames().size() << " coordinates, " << model.NumMarkers()
            << " markers";
  if (!o.ik_setup.empty()) {
    std::cout << " (" << weighted << " with IK weight), " << model.coordinate_tasks().size()
              << " coordinate tasks";
  }
  std::cout << "\n";
  return kExitSuccess;
}

}  // namespace

Command ImportModelCommand() {
  return {
      "import-model", "Import an OpenSim model (.osim) with its IK setup to model.json", [](CLI::App& app) {
        auto o = std::make_shared<ImportModelOptions>();
        app.add_option("FILE", o->input, "OpenSim 4 model (.osim)")->required()->check(CLI::ExistingFile);
        app.add_option("--out", o->output, "Output model.json")->required();
        app.add_option("--marker-set", o->marker_set, "OpenSim marker-set file replacing the model's markers")
            ->check(CLI::ExistingFile);
        app.add_option("--ik-setup", o->ik_setup,
                       "OpenSim IK setup (Setup_IK.xml): marker weights, coordinate tasks")
            ->check(CLI::ExistingFile);
        return [o]() { return ImportModel(*o); };
      }};
}

}  // namespace mocap::apps
