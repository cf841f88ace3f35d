#include "core/io/trc.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/number_format.h"
#include "core/io/text_tokens.h"
#include "core/units.h"

namespace mocap {

TrcFile ParseTrc(const std::string& source, const std::string& text) {
  const std::vector<TextLine> lines = SplitLines(text);
  const auto fail = [&](int line, const std::string& message) -> void {
    throw Error(source, "line " + std::to_string(line), message);
  };
  if (lines.empty() || TrimWhitespace(text).empty()) fail(1, "empty file (expected a TRC header)");
  if (SplitAt(lines[0].text, '\t')[0].substr(0, 12) != "PathFileType") {
    fail(1, "not a TRC file (expected 'PathFileType' first)");
  }
  if (lines.size() < 5) fail(lines.back().number, "file ends inside the 5-line TRC header");
  TrcFile file;
  // Header keys and values.
  const auto keys = SplitAt(lines[1].text, '\t');
  const auto values = SplitAt(lines[2].text, '\t');
  std::map<std::string, std::string> header;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string key(TrimWhitespace(keys[k]));
    if (!key.empty()) header[key] = k < values.size() ? std::string(TrimWhitespace(values[k])) : "";
  }
  const auto value = [&](const std::string& key) {
    const auto it = header.find(key);
    if (it == header.end() || it->second.empty()) fail(2, "missing header key '" + key + "'");
    return it->second;
  };
  double rate_hz = 0;
  if (!ParseFiniteDouble(value("DataRate"), &rate_hz) || rate_hz <= 0)
    fail(3, "bad DataRate '" + value("DataRate") + "'");
  if (header.count("CameraRate")) ParseFiniteDouble(header["CameraRate"], &file.camera_rate_hz);
  long long claimed_frames = 0, claimed_markers = 0;
  if (!ParseInteger(value("NumFrames"), 0, 1LL << 40, &claimed_frames))
    fail(3, "bad NumFrames '" + value("NumFrames") + "'");
  if (!ParseInteger(value("NumMarkers"), 0, 1LL << 40, &claimed_markers)) {
    fail(3, "bad NumMarkers '" + value("NumMarkers") + "'");
  }
  file.units = value("Units");
  const auto to_m = MetresPerUnit(file.units);
  if (!to_m) fail(3, "unknown Units '" + file.units + "' (expected mm, cm, dm, m, in or ft)");

  // Marker names: line 4 after Frame# and Time.
  const auto name_fields = SplitAt(lines[3].text, '\t');
  if (name_fields.size() < 2 || TrimWhitespace(name_fields[0]) != "Frame#")
    fail(4, "expected 'Frame#<tab>Time' and marker names");
  std::vector<std::string> names;
  std::set<std::string> used;
  for (std::size_t k = 2; k < name_fields.size(); ++k) {
    std::string name(TrimWhitespace(name_fields[k]));
    if (name.empty()) continue;
    if (!used.insert(name).second) {
      const std::string original = name;
      for (int n = 2; !used.insert(name = original + "_" + std::to_string(n)).second; ++n) {
      }
      file.warnings.push_back("marker name '" + original + "' used twice; renamed '" + name + "'");
    }
    names.push_back(name);
  }
  if (static_cast<long long>(names.size()) != claimed_markers) {
    file.warnings.push_back("NumMarkers says " + std::to_string(claimed_markers) + ", line 4 names " +
                            std::to_string(names.size()) + " markers; using the names");
  }
  const std::size_t num_markers = names.size();

  // Rows (line 6 on; a blank line 6 is usual).
  struct Row {
    long long frame_number;
    std::size_t line;
  };
  std::vector<Row> rows;
  for (std::size_t l = 5; l < lines.size(); ++l) {
    if (TrimWhitespace(lines[l].text).empty()) continue;
    const std::string_view first = TrimWhitespace(SplitAt(lines[l].text, '\t')[0]);
    long long number = 0;
    if (!ParseInteger(first, -(1LL << 40), 1LL << 40, &number)) {
      fail(lines[l].number, "bad frame number '" + std::string(first) + "'");
    }
    rows.push_back({number, l});
  }
  if (!rows.empty()) file.first_frame_number = static_cast<int>(rows.front().frame_number);
  // Frames are the rows' (placed by number); NumFrames is only checked, so a false count allocates nothing.
  long long max_index = -1;
  for (const Row& r : rows) {
    const long long index = r.frame_number - file.first_frame_number;
    if (index < 0 || index >= 2 * static_cast<long long>(rows.size())) {
      fail(lines[r.line].number, "frame number " + std::to_string(r.frame_number) + " out of order (first " +
                                     std::to_string(file.first_frame_number) + ", " +
                                     std::to_string(rows.size()) + " rows)");
    }
    max_index = std::max(max_index, index);
  }
  const long long num_frames = max_index + 1;
  if (num_frames != claimed_frames) {
    file.warnings.push_back("NumFrames says " + std::to_string(claimed_frames) + ", the rows give " +
                            std::to_string(num_frames) + " frames; using the rows");
  }
  if (num_frames > static_cast<long long>(rows.size())) {
    file.warnings.push_back(std::to_string(num_frames - rows.size()) +
                            " frames have no row: all markers missing");
  }
  // Every sample of a row costs at least its three tabs: a frame count beyond that is not in the file.
  if (num_frames * static_cast<long long>(std::max<std::size_t>(num_markers, 1)) >
      2 * static_cast<long long>(text.size())) {
    fail(lines[rows.back().line].number, "frame numbers leave more frames than the file can hold");
  }
  file.markers = MarkerTrajectories(names, static_cast<int>(num_frames), rate_hz);
  std::vector<bool> seen(num_frames, false);
  for (const Row& r : rows) {
    const TextLine& line = lines[r.line];
    const long long index = r.frame_number - file.first_frame_number;
    if (seen[index]) fail(line.number, "frame " + std::to_string(r.frame_number) + " given twice");
    seen[index] = true;
    const auto fields = SplitAt(line.text, '\t');
    for (std::size_t k = 2 + 3 * num_markers; k < fields.size(); ++k) {
      if (!TrimWhitespace(fields[k]).empty()) {
        fail(line.number, "more values than the " + std::to_string(num_markers) + " markers");
      }
    }
    for (std::size_t m = 0; m < num_markers; ++m) {
      Eigen::Vector3d xyz;
      bool present = true;
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 2 + 3 * m + c;
        const std::string_view field = k < fields.size() ? TrimWhitespace(fields[k]) : std::string_view();
        if (field.empty() || field == "NaN" || field == "nan" || field == "NAN") {
          present = false;
          continue;
        }
        if (!ParseFiniteDouble(field, &xyz[c])) {
          fail(line.number, "bad coordinate '" + std::string(field) + "' of marker '" + names[m] + "'");
        }
      }
      if (present) file.markers.Set(static_cast<int>(index), static_cast<int>(m), {xyz * *to_m, {}, {}});
    }
  }
  return file;
}

TrcFile ReadTrc(const std::string& path) { return ParseTrc(path, ReadFileToString(path)); }

std::string FormatTrc(const std::string& file_name, const MarkerTrajectories& markers,
                      const TrcWriteOptions& options) {
  const auto to_m = MetresPerUnit(options.units);
  MOCAP_CHECK(to_m.has_value(),
              "TrcWriteOptions::units must be mm, cm, dm, m, in or ft, got '" << options.units << "'");
  const double rate = markers.FrameRateHz();
  MOCAP_CHECK(std::isfinite(rate) && rate > 0, "TRC needs a positive frame rate, got " << rate);
  std::ostringstream out;
  const std::string rate_text = FormatDouble(rate);
  out << "PathFileType\t4\t(X/Y/Z)\t" << file_name << "\n"
      << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames"
         "\n"
      << rate_text << '\t' << rate_text << '\t' << markers.NumFrames() << '\t' << markers.NumMarkers() << '\t'
      << options.units << '\t' << rate_text << "\t1\t" << markers.NumFrames() << "\n"
      << "Frame#\tTime";
  for (const std::string& name : markers.MarkerNames()) {
    MOCAP_CHECK(!name.empty() && name.find_first_of("\t\r\n") == std::string::npos,
                "TRC marker names must be non-empty without tabs or line breaks: '" << name << "'");
    out << '\t' << name << "\t\t";
  }
  out << "\n\t";
  for (int m = 1; m <= markers.NumMarkers(); ++m) out << "\tX" << m << "\tY" << m << "\tZ" << m;
  out << "\n\n";
  const double inverse = 1.0 / *to_m;
  for (int f = 0; f < markers.NumFrames(); ++f) {
    out << f + 1 << '\t' << FormatDouble(f / rate);
    for (int m = 0; m < markers.NumMarkers(); ++m) {
      const auto& s = markers.At(f, m);
      if (!s) {
        out << "\t\t\t";
        continue;
      }
      MOCAP_CHECK(s->position_in_world.allFinite(),
                  "TRC: marker " << markers.MarkerNames()[m] << " is not finite");
      for (int c = 0; c < 3; ++c) out << '\t' << FormatDouble(s->position_in_world[c] * inverse);
    }
    out << '\n';
  }
  return out.str();
}

void WriteTrc(const std::string& path, const MarkerTrajectories& markers, const TrcWriteOptions& options) {
  WriteFileAtomically(path, FormatTrc(std::filesystem::path(path).filename().string(), markers, options));
}

}  // namespace mocap
