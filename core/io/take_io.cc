#include "core/io/take_io.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/number_format.h"

namespace mocap {

void ReadObservationsCsv(const std::string& path, Take* take) {
  CsvReader csv(path);
  const int c_frame = csv.RequireColumn("frame");
  const int c_camera = csv.RequireColumn("camera");
  const int c_x = csv.RequireColumn("x_px");
  const int c_y = csv.RequireColumn("y_px");
  const auto c_label = csv.Column("label");
  const auto c_weight = csv.Column("weight");
  std::map<std::string, int, std::less<>> camera_index;
  for (int i = 0; i < static_cast<int>(take->cameras.size()); ++i) camera_index[take->cameras[i]] = i;
  while (csv.Next()) {
    Observation2d o;
    o.frame = csv.Int(c_frame);
    if (o.frame < 0 || o.frame >= take->num_frames) {
      csv.Fail(c_frame, "frame " + std::to_string(o.frame) + " outside [0, " +
                            std::to_string(take->num_frames) + ") of take.json");
    }
    const auto it = camera_index.find(csv.Field(c_camera));
    if (it == camera_index.end()) {
      csv.Fail(c_camera, "unknown camera '" + std::string(csv.Field(c_camera)) + "' (not in take.json)");
    }
    o.camera = it->second;
    o.pixel_px = {csv.Double(c_x), csv.Double(c_y)};
    if (c_label) o.label = std::string(csv.Field(*c_label));
    if (c_weight && !csv.IsBlank(*c_weight)) {
      o.weight = csv.Double(*c_weight);
      if (o.weight < 0) csv.Fail(*c_weight, "weight must not be negative");
    }
    take->observations.push_back(std::move(o));
  }
  take->SortObservations();
}

Take ReadTake(const std::string& dir) {
  const std::string json_path = (std::filesystem::path(dir) / "take.json").string();
  const nlohmann::json json = ReadJsonFile(json_path);
  const JsonCursor root(json, json_path);
  if (root["format"].String() != "mocap-take/1") root["format"].Fail("expected \"mocap-take/1\"");
  Take take;
  take.frame_rate_hz = root["frame_rate_hz"].Double();
  if (!(take.frame_rate_hz > 0)) root["frame_rate_hz"].Fail("frame rate must be positive");
  take.num_frames = root["num_frames"].Int();
  if (take.num_frames < 0) root["num_frames"].Fail("frame count must not be negative");
  const JsonCursor cameras = root["cameras"];
  for (std::size_t i = 0; i < cameras.Size(); ++i) take.cameras.push_back(cameras[i].String());
  ReadObservationsCsv((std::filesystem::path(dir) / "obs.csv").string(), &take);
  return take;
}

void WriteTake(const std::string& dir, const Take& take) {
  take.Check();
  std::string csv = "frame,camera,x_px,y_px,label,weight\n";
  for (const Observation2d& o : take.observations) {
    csv += std::to_string(o.frame) + "," + take.cameras[o.camera] + "," + FormatDouble(o.pixel_px.x()) + "," +
           FormatDouble(o.pixel_px.y()) + "," + o.label + "," + FormatDouble(o.weight) + "\n";
  }
  const std::filesystem::path d(dir);
  WriteFileAtomically(d / "obs.csv", csv);
  WriteJsonFile((d / "take.json").string(), {{"format", "mocap-take/1"},
                                             {"frame_rate_hz", take.frame_rate_hz},
                                             {"num_frames", take.num_frames},
                                             {"cameras", take.cameras}});
}

}  // namespace mocap
