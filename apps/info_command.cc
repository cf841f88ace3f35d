// mocap info FILE [--json]: a summary of any file or take folder the project reads.
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "core/error.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"

namespace mocap::apps {

namespace {

nlohmann::json DescribeTake(const std::string& dir) {
  const Take take = ReadTake(dir);
  std::vector<int> per_camera(take.cameras.size(), 0);
  int labelled = 0;
  for (const Observation2d& o : take.observations) {
    ++per_camera[o.camera];
    labelled += !o.label.empty();
  }
  nlohmann::json cameras = nlohmann::json::array();
  for (std::size_t i = 0; i < take.cameras.size(); ++i) {
    cameras.push_back({{"name", take.cameras[i]}, {"observations", per_camera[i]}});
  }
  return {{"kind", "take"},
          {"frame_rate_hz", take.frame_rate_hz},
          {"num_frames", take.num_frames},
          {"duration_s", take.num_frames / take.frame_rate_hz},
          {"num_observations", take.observations.size()},
          {"num_labelled", labelled},
          {"cameras", cameras}};
}

nlohmann::json DescribeJson(const std::string& path) {
  const nlohmann::json json = ReadJsonFile(path);
  const std::string format = json.is_object() && json.contains("format") && json["format"].is_string()
                                 ? json["format"].get<std::string>()
                                 : "";
  if (format == "mocap-rig/1") {
    const CameraRig rig = RigFromJson(json, path);
    nlohmann::json cameras = nlohmann::json::array();
    for (const Camera& c : rig.cameras) {
      cameras.push_back({{"name", c.name},
                         {"image_size_px", {c.width_px, c.height_px}},
                         {"fx_px", c.fx_px},
                         {"centre_in_world_m", ToJson(c.CentreInWorld())}});
    }
    return {{"kind", "rig"}, {"num_cameras", rig.NumCameras()}, {"cameras", cameras}};
  }
  if (format == "mocap-model/1") {
    const KinematicModel model = ModelFromJson(json, path);
    return {{"kind", "model"},
            {"name", model.Name()},
            {"num_joints", model.NumJoints()},
            {"nq", model.nq()},
            {"nv", model.nv()},
            {"num_markers", model.NumMarkers()},
            {"joints", model.JointNames()},
            {"markers", model.MarkerNames()}};
  }
  if (format == "mocap-take/1") return DescribeTake(std::filesystem::path(path).parent_path().string());
  throw Error(path, "format", "unknown JSON document (expected mocap-rig/1, mocap-model/1 or mocap-take/1)");
}

nlohmann::json DescribeMarkersCsv(const std::string& path) {
  const MarkerTrajectories markers = ReadMarkersCsv(path, 0);
  return {{"kind", "markers"},
          {"num_frames", markers.NumFrames()},
          {"num_markers", markers.NumMarkers()},
          {"markers", markers.MarkerNames()},
          {"num_missing", markers.NumMissing()},
          {"num_frames_with_gaps", markers.NumFramesWithGaps()},
          {"units", "m"},
          {"warnings", {"markers.csv stores no frame rate"}}};
}

nlohmann::json Describe(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw Error(path, "", "no such file or folder");
  if (fs::is_directory(path)) {
    if (fs::exists(fs::path(path) / "take.json")) return DescribeTake(path);
    throw Error(path, "", "a folder, but not a take (no take.json)");
  }
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".json") return DescribeJson(path);
  if (extension == ".csv") return DescribeMarkersCsv(path);
  throw Error(path, "", "unknown file type '" + extension + "'");
}

void PrintHuman(const nlohmann::json& info, int indent = 0) {
  for (const auto& [key, value] : info.items()) {
    std::cout << std::string(indent, ' ') << key << ": ";
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      std::cout << "\n";
      for (const auto& item : value) {
        std::cout << std::string(indent + 2, ' ') << item.dump() << "\n";
      }
    } else if (value.is_string()) {
      std::cout << value.get<std::string>() << "\n";
    } else {
      std::cout << value.dump() << "\n";
    }
  }
}

}  // namespace

Command InfoCommand() {
  return {"info", "Summarise a file or take folder (rig, model, take, markers, ...)", [](CLI::App& app) {
            auto path = std::make_shared<std::string>();
            auto json = std::make_shared<bool>(false);
            app.add_option("FILE", *path, "File or take folder")->required();
            app.add_flag("--json", *json, "Machine-readable output");
            return [path, json]() {
              const nlohmann::json info = Describe(*path);
              if (*json) {
                std::cout << info.dump(2) << "\n";
              } else {
                PrintHuman(info);
              }
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
