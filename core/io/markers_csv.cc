#include "core/io/markers_csv.h"

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/number_format.h"
#include "core/io/text_tokens.h"

namespace mocap {

namespace {

// Without a given frame count, frames x markers may exceed the rows by this factor (or this floor) only.
constexpr long long kMaxSamplesPerRow = 64;
constexpr long long kMaxSamplesWithoutFrameCount = 1 << 20;

// Cameras are indices into a rig; beyond this the field is corrupt (a rig of 65536 cameras is not a rig).
constexpr long long kMaxCameraIndex = 65535;

CameraSet ParseCameras(const CsvReader& csv, int column) {
  const std::string_view field = csv.Field(column);
  CameraSet cameras;
  if (field == "none") return cameras;
  for (std::string_view token : SplitAt(field, ';')) {
    long long camera = 0;
    if (!ParseInteger(TrimWhitespace(token), 0, kMaxCameraIndex, &camera)) {
      csv.Fail(column, "expected camera indices in [0, " + std::to_string(kMaxCameraIndex) +
                           "] separated by ';' or \"none\", found '" + std::string(field) + "'");
    }
    cameras.Insert(static_cast<int>(camera));
  }
  return cameras;
}

std::string FormatCameras(const CameraSet& cameras) {
  if (cameras.Empty()) return "none";
  std::string out;
  for (int c : cameras.Indices()) out += (out.empty() ? "" : ";") + std::to_string(c);
  return out;
}

}  // namespace

MarkerTrajectories ReadMarkersCsv(const std::string& path, double frame_rate_hz, int num_frames) {
  CsvReader csv(path);
  const int c_frame = csv.RequireColumn("frame");
  const int c_marker = csv.RequireColumn("marker");
  const int c_x = csv.RequireColumn("x_m");
  const int c_y = csv.RequireColumn("y_m");
  const int c_z = csv.RequireColumn("z_m");
  const auto c_residual = csv.Column("residual_m");
  const auto c_cameras = csv.Column("cameras");
  const auto c_filled = csv.Column("filled");
  struct Row {
    int frame, marker, line;
    MarkerSample sample;
  };
  std::vector<Row> rows;
  std::vector<std::string> names;
  std::map<std::string, int, std::less<>> index;
  int max_frame = -1;
  while (csv.Next()) {
    Row row;
    row.line = csv.Line();
    row.frame = csv.Int(c_frame);
    if (row.frame < 0) csv.Fail(c_frame, "negative frame");
    if (num_frames >= 0 && row.frame >= num_frames) {
      csv.Fail(c_frame, "frame " + std::to_string(row.frame) + " beyond the " + std::to_string(num_frames) +
                            " frames");
    }
    const std::string_view name = csv.Field(c_marker);
    if (name.empty()) csv.Fail(c_marker, "empty marker name");
    auto it = index.find(name);
    if (it == index.end()) {
      it = index.emplace(std::string(name), static_cast<int>(names.size())).first;
      names.emplace_back(name);
    }
    row.marker = it->second;
    row.sample.position_in_world = {csv.Double(c_x), csv.Double(c_y), csv.Double(c_z)};
    if (c_residual) row.sample.residual_m = csv.OptionalDouble(*c_residual);
    if (c_cameras && !csv.IsBlank(*c_cameras)) row.sample.cameras = ParseCameras(csv, *c_cameras);
    if (c_filled && !csv.IsBlank(*c_filled)) {
      const std::string_view flag = TrimWhitespace(csv.Field(*c_filled));
      if (flag != "0" && flag != "1") {
        csv.Fail(*c_filled, "expected 0, 1 or blank, found '" + std::string(csv.Field(*c_filled)) + "'");
      }
      row.sample.filled = flag == "1";
    }
    max_frame = std::max(max_frame, row.frame);
    rows.push_back(row);
  }
  if (num_frames < 0) {
    // The frame count comes from the largest frame number: bound it by the rows, so that one corrupt frame
    // number cannot allocate frames x markers samples far beyond what the file holds.
    const long long samples = (static_cast<long long>(max_frame) + 1) * static_cast<long long>(names.size());
    if (max_frame == std::numeric_limits<int>::max() ||
        samples >
            std::max(kMaxSamplesWithoutFrameCount, kMaxSamplesPerRow * static_cast<long long>(rows.size()))) {
      const auto last = std::max_element(rows.begin(), rows.end(),
                                         [](const Row& a, const Row& b) { return a.frame < b.frame; });
      throw Error(path, "line " + std::to_string(last->line),
                  "frame " + std::to_string(max_frame) + " leaves " + std::to_string(samples) +
                      " samples for " + std::to_string(rows.size()) +
                      " rows (give the frame count to read so sparse a file)");
    }
  }
  MarkerTrajectories markers(names, num_frames >= 0 ? num_frames : max_frame + 1, frame_rate_hz);
  for (const Row& row : rows) {
    if (markers.At(row.frame, row.marker)) {
      throw Error(path, "line " + std::to_string(row.line),
                  "marker '" + names[row.marker] + "' appears twice in frame " + std::to_string(row.frame));
    }
    markers.Set(row.frame, row.marker, row.sample);
  }
  return markers;
}

void WriteMarkersCsv(const std::string& path, const MarkerTrajectories& markers) {
  bool any_residual = false, any_cameras = false, any_filled = false;
  for (int f = 0; f < markers.NumFrames(); ++f) {
    for (int m = 0; m < markers.NumMarkers(); ++m) {
      if (!markers.At(f, m)) continue;
      any_residual = any_residual || markers.At(f, m)->residual_m.has_value();
      any_cameras = any_cameras || markers.At(f, m)->cameras.has_value();
      any_filled = any_filled || markers.At(f, m)->filled;
    }
  }
  std::string text = std::string("frame,marker,x_m,y_m,z_m") + (any_residual ? ",residual_m" : "") +
                     (any_cameras ? ",cameras" : "") + (any_filled ? ",filled" : "") + "\n";
  for (int f = 0; f < markers.NumFrames(); ++f) {
    for (int m = 0; m < markers.NumMarkers(); ++m) {
      const auto& s = markers.At(f, m);
      if (!s) continue;
      text += std::to_string(f) + "," + markers.MarkerNames()[m] + "," +
              FormatDouble(s->position_in_world.x()) + "," + FormatDouble(s->position_in_world.y()) + "," +
              FormatDouble(s->position_in_world.z());
      if (any_residual) text += "," + (s->residual_m ? FormatDouble(*s->residual_m) : std::string());
      if (any_cameras) text += "," + (s->cameras ? FormatCameras(*s->cameras) : std::string());
      if (any_filled) text += s->filled ? ",1" : ",0";
      text += "\n";
    }
  }
  WriteFileAtomically(path, text);
}

}  // namespace mocap
