#include "core/io/take_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"

namespace mocap {

namespace {

// Name -> index lookups that first try the previous row's answer (rows come grouped by camera and label).
class NameIndex {
 public:
  explicit NameIndex(const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size(); ++i) index_.emplace(names[i], static_cast<int>(i));
  }
  // -1 when unknown.
  int Find(std::string_view name) {
    if (last_ != index_.end() && last_->first == name) return last_->second;
    const auto it = index_.find(name);
    if (it == index_.end()) return -1;
    last_ = it;
    return it->second;
  }
  int FindOrAdd(std::string_view name) {
    const int found = Find(name);
    if (found >= 0) return found;
    last_ = index_.emplace(std::string(name), static_cast<int>(index_.size())).first;
    return last_->second;
  }

 private:
  std::map<std::string, int, std::less<>> index_;
  std::map<std::string, int, std::less<>>::const_iterator last_ = index_.end();
};

template <typename Number>
void AppendNumber(std::string* out, Number value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, end);
}

std::vector<std::optional<ImageSize>> ReadImageSizes(const JsonCursor& root,
                                                     const std::vector<std::string>& cameras) {
  if (!root.Has("image_size_px")) return {};
  const JsonCursor sizes = root["image_size_px"];
  if (!sizes.value().is_object()) sizes.Fail("expected an object {\"camera\": [width, height], ...}");
  std::vector<std::optional<ImageSize>> out(cameras.size());
  for (const auto& [name, value] : sizes.value().items()) {
    const JsonCursor size = sizes[name];
    const auto camera = std::find(cameras.begin(), cameras.end(), name);
    if (camera == cameras.end())
      size.Fail("image size of camera '" + name + "', which the take does not list");
    const ImageSize s{size[0].Int(), size[1].Int()};
    if (size.Size() != 2 || s.width_px <= 0 || s.height_px <= 0) {
      size.Fail("expected [width, height], both positive");
    }
    out[camera - cameras.begin()] = s;
  }
  return out;
}

}  // namespace

void ReadObservationsCsv(const std::string& path, Take* take) {
  std::string text = ReadFileToString(path);
  const std::size_t num_rows = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  CsvReader csv(path, std::move(text));
  const int c_frame = csv.RequireColumn("frame");
  const int c_camera = csv.RequireColumn("camera");
  const int c_x = csv.RequireColumn("x_px");
  const int c_y = csv.RequireColumn("y_px");
  const auto c_label = csv.Column("label");
  const auto c_weight = csv.Column("weight");
  const auto c_diameter = csv.Column("diameter_px");
  MOCAP_CHECK(take->cameras.size() <= 65536, "take: more than 65536 cameras");
  NameIndex cameras(take->cameras);
  NameIndex labels(take->labels);
  // Rows in frame order (as WriteTake writes them) go straight into the table; from the first row out of
  // order on, the frames are kept beside the rows and the rows grouped at the end.
  ObservationsByFrame in_order;
  in_order.Reserve(num_rows);
  std::vector<int> frames;
  std::vector<Observation2d> observations;
  while (csv.Next()) {
    Observation2d o;
    const int frame = csv.Int(c_frame);
    if (frame < 0 || frame >= take->num_frames) {
      csv.Fail(c_frame, "frame " + std::to_string(frame) + " outside [0, " +
                            std::to_string(take->num_frames) + ") of take.json");
    }
    const int camera = cameras.Find(csv.Field(c_camera));
    if (camera < 0) {
      csv.Fail(c_camera, "unknown camera '" + std::string(csv.Field(c_camera)) + "' (not in take.json)");
    }
    o.camera = static_cast<std::uint16_t>(camera);
    o.pixel_px = {csv.Double(c_x), csv.Double(c_y)};
    if (c_label && !csv.IsBlank(*c_label)) {
      const int label = labels.FindOrAdd(csv.Field(*c_label));
      if (label == static_cast<int>(take->labels.size())) take->labels.emplace_back(csv.Field(*c_label));
      o.label = label;
    }
    if (c_weight && !csv.IsBlank(*c_weight)) {
      const double weight = csv.Double(*c_weight);
      if (weight < 0) csv.Fail(*c_weight, "weight must not be negative");
      o.weight = static_cast<float>(weight);
    }
    if (c_diameter && !csv.IsBlank(*c_diameter)) {
      const double diameter = csv.Double(*c_diameter);
      if (!(diameter > 0) || !std::isfinite(static_cast<float>(diameter))) {
        csv.Fail(*c_diameter, "blob diameter must be positive");
      }
      o.SetDiameterPx(diameter);
    }
    if (observations.empty() && frame >= in_order.NumIndexedFrames() - 1) {
      in_order.Add(frame, o);
      continue;
    }
    if (observations.empty()) {
      frames.reserve(num_rows);
      observations.reserve(num_rows);
      for (int f = 0; f < in_order.NumIndexedFrames(); ++f) {
        for (const Observation2d& earlier : in_order.Frame(f)) {
          frames.push_back(f);
          observations.push_back(earlier);
        }
      }
      in_order = ObservationsByFrame();
    }
    frames.push_back(frame);
    observations.push_back(o);
  }
  take->observations =
      observations.empty() ? std::move(in_order) : ObservationsByFrame(frames, std::move(observations));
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
  for (std::size_t i = 0; i < cameras.Size(); ++i) {
    const std::string name = cameras[i].String();
    if (name.empty()) cameras[i].Fail("empty camera name");
    if (std::find(take.cameras.begin(), take.cameras.end(), name) != take.cameras.end()) {
      cameras[i].Fail("camera '" + name + "' listed twice");
    }
    take.cameras.push_back(name);
  }
  if (take.cameras.size() > 65536) cameras.Fail("more than 65536 cameras");
  take.image_sizes = ReadImageSizes(root, take.cameras);
  ReadObservationsCsv((std::filesystem::path(dir) / "obs.csv").string(), &take);
  return take;
}

void WriteTake(const std::string& dir, const Take& take) {
  take.Check();
  const bool any_diameter = std::any_of(take.observations.begin(), take.observations.end(),
                                        [](const Observation2d& o) { return o.has_diameter; });
  std::string csv = any_diameter ? "frame,camera,x_px,y_px,label,weight,diameter_px\n"
                                 : "frame,camera,x_px,y_px,label,weight\n";
  csv.reserve(csv.size() + take.observations.size() * 64);
  for (int f = 0; f < take.observations.NumIndexedFrames(); ++f) {
    for (const Observation2d& o : take.observations.Frame(f)) {
      AppendNumber(&csv, f);
      csv += ',';
      csv += take.cameras[o.camera];
      csv += ',';
      AppendNumber(&csv, o.pixel_px.x());
      csv += ',';
      AppendNumber(&csv, o.pixel_px.y());
      csv += ',';
      csv += take.LabelOf(o);
      csv += ',';
      AppendNumber(&csv, o.weight);
      if (any_diameter) {
        csv += ',';
        if (o.has_diameter) AppendNumber(&csv, o.diameter_px);
      }
      csv += '\n';
    }
  }
  const std::filesystem::path d(dir);
  WriteFileAtomically(d / "obs.csv", csv);
  nlohmann::json json = {{"format", "mocap-take/1"},
                         {"frame_rate_hz", take.frame_rate_hz},
                         {"num_frames", take.num_frames},
                         {"cameras", take.cameras}};
  nlohmann::json sizes = nlohmann::json::object();
  for (std::size_t c = 0; c < take.image_sizes.size(); ++c) {
    if (take.image_sizes[c])
      sizes[take.cameras[c]] = {take.image_sizes[c]->width_px, take.image_sizes[c]->height_px};
  }
  if (!sizes.empty()) json["image_size_px"] = sizes;
  WriteJsonFile((d / "take.json").string(), json);
}

}  // namespace mocap
