// mocap import-keypoints --openpose CAMERA=FOLDER [--openpose CAMERA=FOLDER ...] --names body25b
//   [--rig rig.json] [--rate HZ] [--person N] --out TAKE
// OpenPose's per-frame keypoint files (core/io/openpose_json.h) into a labelled take folder (obs.csv +
// take.json): labels from the keypoint-name table, weights = confidences, camera names as given. With
// --rig, every camera name must be one of the rig's (checked here, so that a typo fails now rather than at
// reconstruction) and the take gets the rig cameras' image sizes.
#include <iostream>

#include "apps/command.h"
#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/io/openpose_json.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"

namespace mocap::apps {

namespace {

struct ImportKeypointsOptions {
  std::vector<std::string> openpose;
  std::string names = "body25b", rig, output;
  double rate_hz = 60;
  int person = 0;
};

int ImportKeypoints(const ImportKeypointsOptions& o) {
  std::vector<OpenPoseCamera> cameras;
  for (const std::string& arg : o.openpose) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) {
      throw UsageError("--openpose expects CAMERA=FOLDER, got '" + arg + "'");
    }
    cameras.push_back({arg.substr(0, eq), arg.substr(eq + 1)});
  }
  OpenPoseImportOptions options{.names = o.names, .person = o.person, .frame_rate_hz = o.rate_hz};
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  Take take = ReadOpenPoseTake(cameras, options);
  if (!o.rig.empty()) {
    const CameraRig rig = ReadRigJson(o.rig);
    const CameraMapping mapping = MapTakeOntoRig(take.cameras, rig, o.rig, MissingRigCameras::kAllow);
    for (int c : mapping.rig_from_take) {
      take.image_sizes.push_back(ImageSize{rig.cameras[c].width_px, rig.cameras[c].height_px});
    }
  }
  WriteTake(o.output, take);
  std::cout << "wrote " << o.output << ": " << take.cameras.size() << " cameras, " << take.num_frames
            << " frames, " << take.NumObservations() << " keypoints (" << take.labels.size() << " names of "
            << o.names << ")\n";
  return kExitSuccess;
}

}  // namespace

Command ImportKeypointsCommand() {
  return {"import-keypoints", "Import 2-D keypoints (OpenPose JSON) into a labelled take", [](CLI::App& app) {
            auto o = std::make_shared<ImportKeypointsOptions>();
            app.add_option("--openpose", o->openpose, "CAMERA=FOLDER of per-frame *.json files (repeat)")
                ->required();
            app.add_option("--names", o->names, "Keypoint-name table")
                ->check(CLI::IsMember({"body25b", "body25"}))
                ->capture_default_str();
            app.add_option("--rig", o->rig, "rig.json whose camera names the take must use");
            app.add_option("--rate", o->rate_hz, "Frame rate, Hz (OpenPose files do not record it)")
                ->capture_default_str();
            app.add_option("--person", o->person, "Index into each file's people")->capture_default_str();
            app.add_option("--out", o->output, "Output take folder")->required();
            return [o]() { return ImportKeypoints(*o); };
          }};
}

}  // namespace mocap::apps
