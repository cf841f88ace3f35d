// mocap info FILE [--json] [--frame N] [--skeleton ASF]: a summary of any file or take folder the project
// reads.
#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "apps/command.h"
#include "core/error.h"
#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/c3d.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_file.h"
#include "core/io/rig_json.h"
#include "core/io/take_io.h"
#include "core/io/trc.h"
#include "core/units.h"
#include "sim/scenario.h"

namespace mocap::apps {

namespace {

nlohmann::json DescribeTake(const std::string& dir) {
  const Take take = ReadTake(dir);
  std::vector<int> per_camera(take.cameras.size(), 0);
  int labelled = 0;
  for (const Observation2d& o : take.observations) {
    ++per_camera[o.camera];
    labelled += o.label != Observation2d::kUnlabelled;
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
                         {"fx_px", c.fx_px()},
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
  if (format == "mocap-scenario/1") {
    const sim::Scenario scenario =
        sim::ScenarioFromJson(json, path, std::filesystem::path(path).parent_path().string());
    nlohmann::json takes = nlohmann::json::array();
    for (const sim::TakeSpec& take : scenario.takes)
      takes.push_back({{"name", take.name}, {"motion", take.motion.TypeName()}});
    return {{"kind", "scenario"},
            {"name", scenario.name},
            {"seed", scenario.seed},
            {"frame_rate_hz", scenario.frame_rate_hz},
            {"num_cameras", scenario.rig_file.empty() ? nlohmann::json(scenario.rig.num_cameras)
                                                      : nlohmann::json(scenario.rig_file)},
            {"takes", takes}};
  }
  if (format.empty() && json.is_object()) {
    std::vector<std::string> keys;
    for (const auto& item : json.items()) keys.push_back(item.key());
    return {{"kind", "JSON document (a report)"}, {"keys", keys}};
  }
  throw Error(
      path, "format",
      "unknown JSON document (expected mocap-rig/1, mocap-model/1, mocap-take/1 or mocap-scenario/1)");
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

// The project's other CSV tables, recognised by their header (guide, section 4, and sim's truth files).
struct CsvKind {
  const char* kind;
  std::vector<std::string> header;   // Leading columns that identify the kind.
  std::vector<std::string> numbers;  // Columns that must hold numbers.
  const char* frame_column;          // Counted for num_frames ("" when none).
  const char* name_column;           // Distinct values listed ("" when none).
  // A reader of its own for the kind, when it has one; otherwise the table is counted by DescribeCsvTable.
  nlohmann::json (*describe)(const std::string& path) = nullptr;
};

const std::vector<CsvKind>& CsvKinds() {
  static const std::vector<CsvKind> kinds = {
      {"markers", {"frame", "marker", "x_m", "y_m", "z_m"}, {}, "", "", &DescribeMarkersCsv},
      {"joint angles (angles.csv)",
       {"frame", "joint", "qw", "qx", "qy", "qz"},
       {"frame", "qw", "qx", "qy", "qz"},
       "frame",
       "joint"},
      {"root positions (root.csv)",
       {"frame", "x_m", "y_m", "z_m"},
       {"frame", "x_m", "y_m", "z_m"},
       "frame",
       ""},
      {"time warp truth (warp.csv)", {"b_frame", "a_frame"}, {"b_frame", "a_frame"}, "b_frame", ""},
      {"DTW path (path.csv)", {"a_frame", "b_frame"}, {"a_frame", "b_frame"}, "", ""},
      {"blob truth (blobs.csv)",
       {"frame", "camera", "x_px", "y_px", "kind", "markers"},
       {"frame", "x_px", "y_px"},
       "frame",
       "kind"},
      {"hidden markers (hidden.csv)", {"frame", "camera", "marker", "reason"}, {"frame"}, "frame", "reason"},
      {"2-D observations (obs.csv)",
       {"frame", "camera", "x_px", "y_px"},
       {"frame", "x_px", "y_px"},
       "frame",
       "camera"},
  };
  return kinds;
}

// Counts rows, frames and names of a recognised table; every numeric column must parse (errors name the
// line).
nlohmann::json DescribeCsvTable(const std::string& path, CsvReader& csv, const CsvKind& kind) {
  std::vector<int> numeric;
  for (const std::string& column : kind.numbers) numeric.push_back(csv.RequireColumn(column));
  const std::optional<int> frame = *kind.frame_column ? csv.Column(kind.frame_column) : std::nullopt;
  const std::optional<int> name = *kind.name_column ? csv.Column(kind.name_column) : std::nullopt;
  std::set<int> frames;
  std::map<std::string, int> names;
  long rows = 0;
  while (csv.Next()) {
    ++rows;
    for (int c : numeric) csv.Double(c);
    if (frame) frames.insert(csv.Int(*frame));
    if (name) ++names[std::string(csv.Field(*name))];
  }
  nlohmann::json info = {{"kind", kind.kind}, {"columns", csv.Header()}, {"num_rows", rows}};
  if (frame) {
    info["num_frames"] = frames.size();
    if (!frames.empty()) info["frames"] = {*frames.begin(), *frames.rbegin()};
  }
  if (name) info[std::string(kind.name_column) + "_counts"] = names;
  if (std::filesystem::path(path).filename() == "obs.csv") {
    info["warnings"] = {"obs.csv is half of a take: `mocap info` on its folder also reads take.json"};
  }
  return info;
}

nlohmann::json DescribeCsv(const std::string& path) {
  CsvReader csv(path);
  const auto& header = csv.Header();
  for (const CsvKind& kind : CsvKinds()) {
    if (header.size() >= kind.header.size() &&
        std::equal(kind.header.begin(), kind.header.end(), header.begin())) {
      return kind.describe ? kind.describe(path) : DescribeCsvTable(path, csv, kind);
    }
  }
  std::string known;
  for (const CsvKind& kind : CsvKinds()) {
    if (!known.empty()) known += "; ";
    for (std::size_t i = 0; i < kind.header.size(); ++i) known += (i ? "," : "") + kind.header[i];
  }
  throw Error(path, "line 1", "unknown CSV header (known headers begin with: " + known + ")");
}

struct InfoOptions {
  std::optional<int> frame;  // C3D: list the points of this frame.
  std::string skeleton;      // AMC: the ASF (default: the single .asf beside it).
};

nlohmann::json MarkerCounts(const MarkerTrajectories& markers) {
  return {{"frame_rate_hz", markers.FrameRateHz()},
          {"num_frames", markers.NumFrames()},
          {"duration_s", markers.FrameRateHz() > 0 ? markers.NumFrames() / markers.FrameRateHz() : 0.0},
          {"num_markers", markers.NumMarkers()},
          {"markers", markers.MarkerNames()},
          {"num_missing", markers.NumMissing()},
          {"num_frames_with_gaps", markers.NumFramesWithGaps()}};
}

nlohmann::json DescribeC3d(const std::string& path, const InfoOptions& options) {
  const C3dFile file = ReadC3d(path);
  nlohmann::json info = {{"kind", "c3d"},
                         {"processor", C3dProcessorName(file.processor)},
                         {"storage", file.float_storage ? "float" : "integer"},
                         {"point_scale", file.point_scale},
                         {"first_frame", file.first_frame}};
  info.update(MarkerCounts(file.points));
  info["num_points"] = file.points.NumMarkers();
  info["units"] = file.point_units;
  info["num_analog_channels"] = file.analog.NumChannels();
  info["analog_rate_hz"] = file.analog.rate_hz;
  info["analog_samples_per_frame"] = file.analog.samples_per_frame;
  info["analog_channels"] = file.analog.names;
  nlohmann::json groups = nlohmann::json::array();
  for (const C3dGroup& g : file.parameters.groups) groups.push_back(g.name);
  info["parameter_groups"] = groups;
  info["num_parameters"] = file.parameters.NumParameters();
  info["warnings"] = file.warnings;
  if (options.frame) {
    const int f = *options.frame;
    MOCAP_CHECK(f >= 0 && f < file.points.NumFrames(),
                "--frame " << f << " out of range [0, " << file.points.NumFrames() << ")");
    // In the file's own unit (C3D readers take an unknown POINT:UNITS as mm and warn).
    const std::optional<double> file_to_m = MetresPerUnit(file.point_units);
    const double to_m = file_to_m.value_or(1e-3);
    const std::string unit = file_to_m ? file.point_units : "mm";
    nlohmann::json points = nlohmann::json::array();
    for (int i = 0; i < file.points.NumMarkers(); ++i) {
      const auto& s = file.points.At(f, i);
      if (!s) {
        points.push_back({{"name", file.points.MarkerNames()[i]}, {"missing", true}});
        continue;
      }
      const Eigen::Vector3d p = s->position_in_world / to_m;
      points.push_back(
          {{"name", file.points.MarkerNames()[i]},
           {"position_" + unit, {p.x(), p.y(), p.z()}},
           {"residual_" + unit, s->residual_m ? nlohmann::json(*s->residual_m / to_m) : nullptr},
           {"camera_mask", s->cameras ? nlohmann::json(s->cameras->Mask(kC3dCameraMaskBits)) : nullptr}});
    }
    info["frame"] = f;
    info["frame_points"] = points;
  }
  return info;
}

nlohmann::json DescribeTrc(const std::string& path) {
  const TrcFile file = ReadTrc(path);
  nlohmann::json info = {{"kind", "trc"}};
  info.update(MarkerCounts(file.markers));
  info["units"] = file.units;
  info["first_frame_number"] = file.first_frame_number;
  info["warnings"] = file.warnings;
  return info;
}

nlohmann::json DescribeMotion(const std::string& path, const std::string& extension,
                              const InfoOptions& options) {
  const MotionFile file = ReadMotionFile(path, options.skeleton);
  const Motion& motion = file.motion;
  nlohmann::json warnings = nlohmann::json::array();
  std::string units;
  if (extension == ".bvh") {
    units = "file lengths x " + std::to_string(kCmuLengthToM) + " = m (CMU unit)";
  } else {
    units = "file lengths x 0.0254 / ':units length' = m";
    if (extension == ".amc") warnings.push_back("AMC stores no frame rate: 120 Hz (CMU) assumed");
  }
  int num_end = 0;
  for (int j = 0; j < file.model.NumJoints(); ++j) {
    num_end += file.model.joint(j).type == JointType::kFixed && file.model.Children(j).empty();
  }
  return {{"kind", extension.substr(1)},
          {"frame_rate_hz", motion.FrameRateHz()},
          {"num_frames", motion.NumFrames()},
          {"duration_s", motion.NumFrames() / motion.FrameRateHz()},
          {"num_joints", file.model.NumJoints()},
          {"num_end_points", num_end},
          {"joints", file.model.JointNames()},
          {"units", units},
          {"up_axis", "y"},
          {"warnings", warnings}};
}

nlohmann::json Describe(const std::string& path, const InfoOptions& options) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw Error(path, "", "no such file or folder");
  if (fs::is_directory(path)) {
    if (fs::exists(fs::path(path) / "take.json")) return DescribeTake(path);
    throw Error(path, "", "a folder, but not a take (no take.json)");
  }
  const std::string extension = LowerCaseExtension(path);
  MOCAP_CHECK(!options.frame || extension == ".c3d", "--frame applies to C3D files only");
  if (extension == ".json") return DescribeJson(path);
  if (extension == ".csv") return DescribeCsv(path);
  if (extension == ".c3d") return DescribeC3d(path, options);
  if (extension == ".trc") return DescribeTrc(path);
  if (extension == ".bvh" || extension == ".amc" || extension == ".asf") {
    return DescribeMotion(path, extension, options);
  }
  throw Error(path, "", "unknown file type '" + extension + "'");
}

// Names read from files (C3D labels, CSV fields) need not be UTF-8: bad bytes print as U+FFFD instead of
// making nlohmann::json throw.
std::string Dump(const nlohmann::json& value, int indent = -1) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

// An unknown value (JSON null: a residual the file does not store) reads "unknown".
nlohmann::json WithUnknowns(nlohmann::json item) {
  if (item.is_object()) {
    for (auto& [key, value] : item.items()) {
      if (value.is_null()) value = "unknown";
    }
  }
  return item;
}

void PrintHuman(const nlohmann::json& info, int indent = 0) {
  if (info.contains("kind"))
    std::cout << std::string(indent, ' ') << "kind: " << info["kind"].get<std::string>() << "\n";
  for (const auto& [key, value] : info.items()) {
    if (key == "kind") continue;
    std::cout << std::string(indent, ' ') << key << ": ";
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      std::cout << "\n";
      for (const auto& item : value) {
        std::cout << std::string(indent + 2, ' ') << Dump(WithUnknowns(item)) << "\n";
      }
    } else if (value.is_string()) {
      std::cout << value.get<std::string>() << "\n";
    } else {
      std::cout << Dump(value) << "\n";
    }
  }
}

}  // namespace

Command InfoCommand() {
  return {"info", "Summarise a file or take folder (rig, model, take, markers, c3d, trc, bvh, asf, amc)",
          [](CLI::App& app) {
            auto path = std::make_shared<std::string>();
            auto json = std::make_shared<bool>(false);
            auto options = std::make_shared<InfoOptions>();
            auto frame = std::make_shared<std::optional<int>>();
            app.add_option("FILE", *path, "File or take folder")->required();
            app.add_flag("--json", *json, "Machine-readable output");
            app.add_option("--frame", *frame,
                           "C3D: list the points of this frame (from 0) with residual and camera mask");
            app.add_option("--skeleton", options->skeleton,
                           "AMC: its ASF skeleton (default: the single .asf beside it)");
            return [path, json, options, frame]() {
              options->frame = *frame;
              const nlohmann::json info = Describe(*path, *options);
              if (*json) {
                std::cout << Dump(info, 2) << "\n";
              } else {
                PrintHuman(info);
              }
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
