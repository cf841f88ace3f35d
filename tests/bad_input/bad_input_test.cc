// The bad-input catalogue (guide, sections 5 and 6): the built binary run on broken inputs. Each case expects
// exit 1 (bad content of a file) or 2 (a bad command-line value) with a message naming the file and the place,
// or exit 0 with a documented fallback that the run reports; and after every run the output (a --out folder or
// an OUT file) holds no temporary file and only complete files. The table below is the catalogue; the same
// table, case by case, is in docs/RELIABILITY.md ("Bad-input catalogue").
//
// The broken inputs are made from one small simulated session (kScenario), written once into the build tree
// and shared by every case and every process (ctest runs each case in its own process), and from a few small
// files of ../shared/data (cases marked needs_data skip loudly without it).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tests/apps/run_mocap.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadFile;
using testing::RunMocap;

// Four cameras, a short wand wave, a static trial and one step of walking: about a second to simulate.
constexpr char kScenario[] = R"({"format": "mocap-scenario/1", "name": "bad-input", "seed": 3,
  "rig": {"num_cameras": 4}, "wand": {"num_frames": 120},
  "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 0.25}},
            {"name": "walk", "motion": {"type": "walk", "num_steps": 1}}]})";

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// The session, simulated by the first process that needs it (into a private folder, then renamed, so that
// processes running side by side never see half of one). Keyed on the binary's time stamp: a rebuilt binary
// simulates afresh.
const fs::path& Session() {
  static const fs::path session = [] {
    const fs::path binary = fs::path(MOCAP_BINARY_DIR) / "bin" / "mocap";
    const auto stamp = fs::last_write_time(binary).time_since_epoch().count();
    const fs::path root = fs::path(MOCAP_BINARY_DIR) / "test-scratch" / "bad_input";
    const fs::path dir = root / ("session-" + std::to_string(stamp));
    if (fs::is_regular_file(dir / "report.json")) return dir;
    const fs::path work = root / ("simulating-" + std::to_string(::getpid()));
    fs::remove_all(work);
    fs::create_directories(work);
    WriteText(work / "scenario.json", kScenario);
    std::string output;
    const int status = RunMocap(work, "simulate --scenario scenario.json --out session", &output);
    if (status != 0) ADD_FAILURE() << "simulating the session failed: " << output;
    // The formats the simulation does not write: TRC, TOML and a DTW path (the diagonal of walk on itself).
    const std::string extras[] = {
        "convert session/takes/walk/truth/markers.c3d session/takes/walk/truth/markers.trc",
        "export-calib session/truth/rig.json --format toml --out session/rig.toml"};
    for (const std::string& extra : extras) {
      if (RunMocap(work, extra, &output) != 0) ADD_FAILURE() << "mocap " << extra << ": " << output;
    }
    std::string path = "a_frame,b_frame\n";
    for (int f = 0; f < 66; ++f) path += std::to_string(f) + "," + std::to_string(f) + "\n";
    WriteText(work / "session" / "path.csv", path);
    std::error_code ignored;
    fs::rename(work / "session", dir, ignored);  // Fails harmlessly when another process got there first.
    std::vector<fs::path> earlier;               // Sessions of earlier binaries.
    for (const fs::directory_entry& e : fs::directory_iterator(root))
      if (e.path().filename().string().rfind("session-", 0) == 0 && e.path() != dir)
        earlier.push_back(e.path());
    for (const fs::path& old : earlier) fs::remove_all(old, ignored);
    fs::remove_all(work);
    return dir;
  }();
  return session;
}

fs::path Walk() { return Session() / "takes" / "walk"; }
fs::path WalkTruth() { return Walk() / "truth"; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

std::vector<std::string> SplitFields(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.push_back("");
  return fields;
}

std::string JoinFields(const std::vector<std::string>& fields, char separator) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? std::string(1, separator) : "") + fields[i];
  return line;
}

// `source` with field `field` (from 0) of line `line` (from 1) replaced by `value`.
std::string WithField(const std::string& source, int line, int field, const std::string& value,
                      char separator = ',') {
  std::vector<std::string> lines = Lines(source);
  std::vector<std::string> fields = SplitFields(lines.at(line - 1), separator);
  fields.at(field) = value;
  lines[line - 1] = JoinFields(fields, separator);
  return JoinLines(lines);
}

// Every line of a CSV file for which `keep` holds (the header always stays).
std::string FilterRows(const std::string& source,
                       const std::function<bool(const std::vector<std::string>&)>& keep) {
  std::vector<std::string> lines = Lines(source), kept = {lines.at(0)};
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (keep(SplitFields(lines[i], ','))) kept.push_back(lines[i]);
  return JoinLines(kept);
}

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadFile(path)); }
void WriteJson(const fs::path& path, const nlohmann::json& json) { WriteText(path, json.dump(1)); }

// The C3D file with the 16-bit word `word` (from 1) of its header replaced.
std::string WithC3dHeaderWord(const fs::path& path, int word, std::uint16_t value) {
  std::string bytes = ReadFile(path);
  bytes[2 * (word - 1)] = static_cast<char>(value & 0xff);
  bytes[2 * (word - 1) + 1] = static_cast<char>(value >> 8);
  return bytes;
}

struct BadInputCase {
  std::string name;
  // Writes the broken input into the case's folder (the commands run there).
  std::function<void(const fs::path& dir)> make;
  // The command line after `mocap`; {session} is the simulated session's folder, {data} the real data's.
  std::string command;
  int exit_code;
  std::vector<std::string> expected;  // In the output, or (exit 0) in the output or OUT/report.json.
  std::string out = "out";  // The output folder or file that must hold nothing half-written; "": none.
  bool needs_data = false;
  // A fallback's own check of what the run wrote (the case's folder), beyond the expected substrings.
  std::function<void(const fs::path& dir)> check = nullptr;
};

std::string Substitute(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at; (at = text.find(key)) != std::string::npos;) text.replace(at, key.size(), value);
  return text;
}

// A file the run left is complete: JSON parses, text ends with a newline, PNG ends with IEND, and the formats
// `mocap info` reads are read by it.
void ExpectComplete(const fs::path& file) {
  const std::string name = file.filename().string();
  EXPECT_THAT(name, Not(HasSubstr(".tmp"))) << "temporary file left: " << file;
  const std::string ext = file.extension().string();
  const std::string text = ReadFile(file);
  if (ext == ".json") {
    EXPECT_TRUE(nlohmann::json::accept(text)) << "incomplete JSON: " << file;
  } else if (ext == ".csv" || ext == ".trc" || ext == ".bvh" || ext == ".md" || ext == ".html") {
    EXPECT_TRUE(!text.empty() && text.back() == '\n') << "incomplete text file: " << file;
  } else if (ext == ".png") {
    EXPECT_TRUE(text.size() > 12 && text.compare(text.size() - 8, 4, "IEND") == 0)
        << "incomplete PNG: " << file;
  }
  if (ext == ".c3d" || ext == ".trc" || ext == ".bvh" || name == "rig.json") {
    std::string output;
    EXPECT_EQ(RunMocap("info '" + file.string() + "'", &output), 0) << file << " is unreadable: " << output;
  }
}

void ExpectNothingHalfWritten(const fs::path& out) {
  if (fs::is_directory(out)) {
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(out))
      if (e.is_regular_file()) ExpectComplete(e.path());
    return;
  }
  if (fs::is_regular_file(out)) ExpectComplete(out);
  if (!fs::is_directory(out.parent_path())) return;
  for (const fs::directory_entry& e : fs::directory_iterator(out.parent_path())) {
    EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(out.filename().string() + ".tmp")))
        << "temporary file left: " << e.path();
  }
}

std::vector<BadInputCase> Catalogue();

// gtest prints a failing parameter with this (not as bytes).
void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, Case) {
  const BadInputCase& c = GetParam();
  if (c.needs_data) {
    MOCAP_TEST_DATA_PATH(data, ".");
  }
  const fs::path dir = testing::ScratchDir("case");
  c.make(dir);
  const std::string command = Substitute(Substitute(c.command, "{session}", "'" + Session().string() + "'"),
                                         "{data}", "'" + testing::TestDataRoot().string() + "'");
  std::string output;
  WriteText(dir / "command.txt", "mocap " + c.command + "\n");  // For whoever inspects a failed case.
  EXPECT_EQ(RunMocap(dir, command, &output), c.exit_code) << "mocap " << command << "\n" << output;
  const std::string report = c.exit_code == 0 ? ReadFile(dir / c.out / "report.json") : "";
  for (const std::string& expected : c.expected) {
    EXPECT_TRUE(output.find(expected) != std::string::npos || report.find(expected) != std::string::npos)
        << "expected '" << expected << "' in the output of mocap " << command << ":\n"
        << output;
  }
  // Only an internal error shows the checked expression and a source line; bad input never is one.
  EXPECT_THAT(output, Not(HasSubstr("internal error")));
  EXPECT_THAT(output, Not(HasSubstr(".cc:")));
  if (!c.out.empty()) ExpectNothingHalfWritten(dir / c.out);
  if (c.check) c.check(dir);
}

// The catalogue's table in docs/RELIABILITY.md lists every case with the exit code or fallback it gets.
TEST(BadInputCatalogue, IsTheTableInReliabilityMd) {
  const std::string doc = ReadFile(testing::SourceRoot() / "docs" / "RELIABILITY.md");
  ASSERT_FALSE(doc.empty());
  for (const BadInputCase& c : Catalogue()) {
    const std::size_t row = doc.find("| `" + c.name + "` |");
    ASSERT_NE(row, std::string::npos) << c.name << " is not in docs/RELIABILITY.md";
    const std::string line = doc.substr(row, doc.find('\n', row) - row);
    const std::string gets =
        c.exit_code == 0 ? "| fallback: " : "| exit " + std::to_string(c.exit_code) + ": ";
    EXPECT_THAT(line, HasSubstr(gets)) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<BadInputCase>& param) {
                           return param.param.name;
                         });

// A 1x1 grey PNG, for the image reader's cases.
std::string OnePixelPng() {
  static const unsigned char kBytes[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00,
      0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00, 0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00,
      0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01,
      0x48, 0xaf, 0xa4, 0x71, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  return std::string(reinterpret_cast<const char*>(kBytes), sizeof(kBytes));
}

// `text` with the first occurrence of `from` replaced by `to` (a test error when absent).
std::string ReplaceFirst(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// `text` with the number after the first `key` replaced by `value`.
std::string WithFirstNumberAfter(std::string text, const std::string& key, const std::string& value) {
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos) << "'" << key << "' not found";
  if (at == std::string::npos) return text;
  const std::size_t begin = at + key.size(), end = text.find_first_of(", ]\n", begin);
  return text.replace(begin, end - begin, value);
}

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

std::vector<BadInputCase> Catalogue() {
  using Make = std::function<void(const fs::path&)>;
  using Source = std::function<fs::path()>;
  // Writes `to` as a function of a source file's text.
  const auto edit = [](Source from, std::string to, std::function<std::string(const std::string&)> change) {
    return Make([from, to, change](const fs::path& dir) { WriteText(dir / to, change(ReadFile(from()))); });
  };
  const auto text = [](std::string to, std::string content) {
    return Make([to, content](const fs::path& dir) { WriteText(dir / to, content); });
  };
  const auto head = [](Source from, std::string to, double fraction) {
    return Make([from, to, fraction](const fs::path& dir) {
      const std::string bytes = ReadFile(from());
      WriteText(dir / to, bytes.substr(0, static_cast<std::size_t>(fraction * bytes.size())));
    });
  };
  const auto replace = [edit](Source from, std::string to, std::string a, std::string b) {
    return edit(from, to, [a, b](const std::string& t) { return ReplaceFirst(t, a, b); });
  };
  const auto field = [edit](Source from, std::string to, int line, int column, std::string value,
                            char separator = ',') {
    return edit(from, to, [=](const std::string& t) { return WithField(t, line, column, value, separator); });
  };
  const auto data = [](std::string relative) {
    return Source([relative] { return testing::TestDataRoot() / relative; });
  };
  const Source c3d = [] { return WalkTruth() / "markers.c3d"; };
  const Source trc = [] { return WalkTruth() / "markers.trc"; };
  const Source markers_csv = [] { return WalkTruth() / "markers.csv"; };
  const Source bvh = [] { return WalkTruth() / "motion.bvh"; };
  const Source angles = [] { return WalkTruth() / "angles.csv"; };
  const Source root = [] { return WalkTruth() / "root.csv"; };
  const Source rig = [] { return Session() / "truth" / "rig.json"; };
  const Source model = [] { return Session() / "truth" / "model.json"; };
  const Source scenario = [] { return Session() / "scenario.json"; };
  const Source obs = [] { return Walk() / "obs.csv"; };
  const Source take_json = [] { return Walk() / "take.json"; };
  const Source path_csv = [] { return Session() / "path.csv"; };
  const Source toml = [] { return Session() / "rig.toml"; };
  const Source asf = data("motion/cmu-35-asfamc/35.asf");
  const Source amc = data("motion/cmu-35-asfamc/35_01.amc");
  const Source osim = data("ik/opensim-gait2354/gait2354_simbody.osim");
  const Source qca = data("calib/pose2sim-demo-qualisys4cam/Calib.qca.txt");
  // A take folder "take" with a broken obs.csv or take.json (the other file is the walk's).
  const auto take_with = [](Make broken, bool broken_is_obs) {
    return Make([broken, broken_is_obs](const fs::path& dir) {
      fs::create_directories(dir / "take");
      fs::copy_file(broken_is_obs ? Walk() / "take.json" : Walk() / "obs.csv",
                    dir / "take" / (broken_is_obs ? "take.json" : "obs.csv"));
      broken(dir);
    });
  };
  // The angles.csv + root.csv pair with one of them broken.
  const auto motion_with = [](Make broken, std::string other) {
    return Make([broken, other](const fs::path& dir) {
      fs::copy_file(WalkTruth() / other, dir / other);
      broken(dir);
    });
  };
  const auto json_edit = [](Source from, std::string to, std::function<void(nlohmann::json&)> change) {
    return Make([from, to, change](const fs::path& dir) {
      nlohmann::json json = ReadJson(from());
      change(json);
      WriteJson(dir / to, json);
    });
  };
  const auto both = [](Make a, Make b) {
    return Make([a, b](const fs::path& dir) {
      a(dir);
      b(dir);
    });
  };
  const auto folder = [](std::string name) {
    return Make([name](const fs::path& dir) { fs::create_directories(dir / name); });
  };
  const Make nothing = [](const fs::path&) {};
  const std::string walk_take = "{session}/takes/walk";
  const std::string reconstruct = "reconstruct --rig {session}/truth/rig.json --obs ";
  const std::string view_path =
      "view {session}/takes/walk/truth/markers.c3d {session}/takes/walk/truth/markers.c3d --path path.csv "
      "--export out.html";
  const std::string compare_angles =
      "compare angles.csv angles.csv --model {session}/truth/model.json --rate 120 --out out";
  const std::string ik = "ik --markers {session}/takes/walk/truth/markers.c3d --out out --model ";
  const std::string openpose = "import-keypoints --openpose cam01=op --out out";
  const std::string detect =
      "detect --images images --rig {session}/truth/rig.json --frame-rate 120 --out out";
  const std::string keypoints = R"({"version": 1.3, "people": [{"pose_keypoints_2d": [)";

  // The take "take" with LFHD's views from cam01 only, labelled (as `reconstruct --labelled` reads).
  const Make one_camera_marker = [](const fs::path& dir) {
    fs::create_directories(dir / "take");
    fs::copy_file(Walk() / "take.json", dir / "take" / "take.json");
    std::vector<std::string> lines = Lines(ReadFile(WalkTruth() / "blobs.csv")),
                             out = {"frame,camera,x_px,y_px,label,weight"};
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const std::vector<std::string> f = SplitFields(lines[i], ',');  // frame,camera,x,y,kind,markers,...
      if (f.at(4) != "marker" || (f.at(5) == "LFHD" && f.at(1) != "cam01")) continue;
      out.push_back(f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "," + f[5] + ",1");
    }
    WriteText(dir / "take" / "obs.csv", JoinLines(out));
  };
  // The wand wave with cam01 and cam02 in its first half only and cam03 and cam04 in its second.
  const Make disconnected_wand = [](const fs::path& dir) {
    fs::create_directories(dir / "wand");
    fs::copy_file(Session() / "calibration/wand/take.json", dir / "wand" / "take.json");
    WriteText(
        dir / "wand" / "obs.csv",
        FilterRows(ReadFile(Session() / "calibration/wand/obs.csv"), [](const std::vector<std::string>& f) {
          const bool first_pair = f.at(1) == "cam01" || f.at(1) == "cam02";
          return (std::stoi(f.at(0)) < 60) == first_pair;
        }));
  };
  // A rig whose cam01 sits at the static trial's LFHD marker (frame 0), and a scenario simulating that
  // trial with it.
  const Make camera_at_marker = [](const fs::path& dir) {
    nlohmann::json json = ReadJson(Session() / "truth" / "rig.json");
    const std::vector<std::string> row =
        SplitFields(Lines(ReadFile(Session() / "takes/static/truth/markers.csv")).at(1), ',');
    const double p[3] = {std::stod(row.at(2)), std::stod(row.at(3)), std::stod(row.at(4))};
    nlohmann::json& pose = json["cameras"][0]["cam_from_world"];
    for (int i = 0; i < 3; ++i) {
      double t = 0;
      for (int k = 0; k < 3; ++k) t -= pose["R"][i][k].get<double>() * p[k];
      pose["t_m"][i] = t;  // t = -R c puts the centre c at the marker.
    }
    WriteJson(dir / "rig.json", json);
    WriteText(dir / "scenario.json", R"({"format": "mocap-scenario/1", "name": "at-marker", "seed": 3,
      "rig": {"file": "rig.json"}, "wand": {"enabled": false}, "lframe": {"enabled": false},
      "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 0.25}}]})");
  };

  return {
      // --- C3D.
      {"C3dEmpty", text("m.c3d", ""), "convert m.c3d out.trc", 1, {"m.c3d:byte 0: empty file"}, "out.trc"},
      {"C3dTruncatedInItsParameters",
       head(c3d, "m.c3d", 0.02),
       "convert m.c3d out.trc",
       1,
       {"m.c3d:byte ", "past the end of the file"},
       "out.trc"},
      {"C3dTruncatedInItsData",
       head(c3d, "m.c3d", 0.6),
       "convert m.c3d out.trc",
       0,
       {"m.c3d: warning: the file claims 66 frames but holds "},
       "out.trc"},
      {"C3dHeaderFramesDisagreeWithPointFrames",
       [](const fs::path& dir) {
         WriteText(dir / "m.c3d", WithC3dHeaderWord(WalkTruth() / "markers.c3d", 5, 200));
       },
       "convert m.c3d out.trc",
       0,
       {"the parameters say 66, the header 200; using the parameters"},
       "out.trc"},
      // --- TRC.
      {"TrcEmpty", text("m.trc", ""), "convert m.trc out.c3d", 1, {"m.trc:line 1: empty file"}, "out.c3d"},
      {"TrcTruncatedInItsHeader",
       head(trc, "m.trc", 0.002),
       "convert m.trc out.c3d",
       1,
       {"m.trc:line "},
       "out.c3d"},
      {"TrcTruncatedInARow",
       head(trc, "m.trc", 0.5),
       "convert m.trc out.c3d",
       0,
       {"NumFrames says 66, the rows give "},
       "out.c3d"},
      {"TrcNumFramesDisagreesWithRows",
       field(trc, "m.trc", 3, 2, "70", '\t'),
       "convert m.trc out.c3d",
       0,
       {"NumFrames says 70, the rows give 66 frames; using the rows"},
       "out.c3d"},
      {"TrcInfinity",
       field(trc, "m.trc", 7, 2, "inf", '\t'),
       "convert m.trc out.c3d",
       1,
       {"m.trc:line 7", "'inf'"},
       "out.c3d"},
      {"TrcNanIsAMissingSample",
       field(trc, "m.trc", 7, 2, "NaN", '\t'),
       "info m.trc",
       0,
       {"num_missing: 1"},
       ""},
      {"TrcDuplicateMarker",
       replace(trc, "m.trc", "\tRFHD\t", "\tLFHD\t"),
       "convert m.trc out.c3d",
       0,
       {"m.trc: warning: marker name 'LFHD' used twice; renamed 'LFHD_2'"},
       "out.c3d"},
      // --- markers.csv.
      {"MarkersCsvEmpty",
       text("m.csv", ""),
       "convert m.csv out.c3d --rate 120",
       1,
       {"m.csv:line 1: empty file"},
       "out.c3d"},
      {"MarkersCsvTruncated",
       head(markers_csv, "m.csv", 0.5),
       "convert m.csv out.c3d --rate 120",
       1,
       {"m.csv:line ", "fields"},
       "out.c3d"},
      {"MarkersCsvNan",
       field(markers_csv, "m.csv", 5, 2, "nan"),
       "convert m.csv out.c3d --rate 120",
       1,
       {"m.csv:line 5, column 'x_m': expected a finite number, found 'nan'"},
       "out.c3d"},
      {"MarkersCsvInfinity",
       field(markers_csv, "m.csv", 5, 4, "-inf"),
       "convert m.csv out.c3d --rate 120",
       1,
       {"m.csv:line 5, column 'z_m': expected a finite number, found '-inf'"},
       "out.c3d"},
      {"MarkersCsvDuplicateRow",
       edit(markers_csv, "m.csv",
            [](const std::string& t) {
              auto l = Lines(t);
              l.insert(l.begin() + 2, l[1]);
              return JoinLines(l);
            }),
       "convert m.csv out.c3d --rate 120",
       1,
       {"m.csv:line 3", "LFHD"},
       "out.c3d"},
      // --- BVH.
      {"BvhEmpty", text("m.bvh", ""), "convert m.bvh out.bvh", 1, {"m.bvh:line 1: empty file"}, "out.bvh"},
      {"BvhTruncatedInItsHierarchy",
       head(bvh, "m.bvh", 0.05),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line ", "unexpected end of file"},
       "out.bvh"},
      {"BvhTruncatedInItsMotion",
       head(bvh, "m.bvh", 0.9),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line ", "truncated: 'Frames: 66' but the file holds "},
       "out.bvh"},
      {"BvhFramesDisagreesWithRows",
       replace(bvh, "m.bvh", "Frames: 66", "Frames: 60"),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line ", "after the last of 60 frames"},
       "out.bvh"},
      {"BvhNan",
       field(bvh, "m.bvh", 125, 2, "nan", ' '),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line 125: frame 5: bad channel value 'nan'"},
       "out.bvh"},
      {"BvhInfinity",
       field(bvh, "m.bvh", 125, 2, "inf", ' '),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line 125: frame 5: bad channel value 'inf'"},
       "out.bvh"},
      {"BvhDuplicateJoint",
       replace(bvh, "m.bvh", "JOINT r_toes", "JOINT l_toes"),
       "convert m.bvh out.bvh",
       1,
       {"m.bvh:line ", "l_toes"},
       "out.bvh"},
      // --- ASF/AMC (CMU subject 35).
      {"AsfEmpty", text("m.asf", ""), "info m.asf", 1, {"m.asf:line 1: empty file"}, ""},
      {"AsfTruncated", head(asf, "m.asf", 0.4), "info m.asf", 1, {"m.asf:line "}, "", true},
      {"AsfDuplicateBone",
       replace(asf, "m.asf", "name rfoot", "name lfoot"),
       "info m.asf",
       1,
       {"m.asf:line ", "lfoot"},
       "",
       true},
      {"AmcEmpty",
       both(text("m.amc", ""), [asf](const fs::path& dir) { fs::copy_file(asf(), dir / "m.asf"); }),
       "convert m.amc out.bvh",
       1,
       {"m.amc:line 1"},
       "out.bvh",
       true},
      {"AmcTruncated",
       both(head(amc, "m.amc", 0.07), [asf](const fs::path& dir) { fs::copy_file(asf(), dir / "m.asf"); }),
       "convert m.amc out.bvh",
       1,
       {"m.amc:line ", "root needs 6 values, got "},
       "out.bvh",
       true},
      {"AmcNan",
       both(replace(amc, "m.amc", "upperneck 19.9238", "upperneck nan"),
            [asf](const fs::path& dir) { fs::copy_file(asf(), dir / "m.asf"); }),
       "convert m.amc out.bvh",
       1,
       {"m.amc:line 40", "nan"},
       "out.bvh",
       true},
      // --- angles.csv + root.csv.
      {"AnglesCsvEmpty",
       motion_with(text("angles.csv", ""), "root.csv"),
       compare_angles,
       1,
       {"angles.csv:line 1: empty file"},
       "out"},
      {"RootCsvEmpty",
       motion_with(text("root.csv", ""), "angles.csv"),
       compare_angles,
       1,
       {"root.csv:line 1: empty file"}},
      {"AnglesCsvTruncated",
       motion_with(head(angles, "angles.csv", 0.5), "root.csv"),
       compare_angles,
       1,
       {"angles.csv:line "},
       "out"},
      {"AnglesCsvNan",
       motion_with(field(angles, "angles.csv", 3, 2, "nan"), "root.csv"),
       compare_angles,
       1,
       {"angles.csv:line 3, column 'qw': expected a finite number, found 'nan'"},
       "out"},
      {"RootCsvInfinity",
       motion_with(field(root, "root.csv", 3, 2, "inf"), "angles.csv"),
       compare_angles,
       1,
       {"root.csv:line 3, column 'y_m': expected a finite number, found 'inf'"},
       "out"},
      {"AnglesCsvUnknownJoint",
       motion_with(replace(angles, "angles.csv", ",lumbar,", ",lumbarr,"), "root.csv"),
       compare_angles,
       1,
       {"angles.csv:line ", "lumbarr"},
       "out"},
      // --- rig.json (through reconstruct).
      {"RigEmpty",
       text("rig.json", ""),
       "reconstruct --rig rig.json --obs " + walk_take + " --out out",
       1,
       {"rig.json:line 1, column 1: invalid JSON"}},
      {"RigTruncated",
       head(rig, "rig.json", 0.5),
       "reconstruct --rig rig.json --obs " + walk_take + " --out out",
       1,
       {"rig.json:line ", "invalid JSON"}},
      {"RigNan",
       replace(rig, "rig.json", "\"fx_px\": ", "\"fx_px\": NaN, \"x\": "),
       "reconstruct --rig rig.json --obs " + walk_take + " --out out",
       1,
       {"rig.json:line ", "invalid JSON"}},
      {"RigInfinity",
       replace(rig, "rig.json", "\"cx_px\": ", "\"cx_px\": 1e999, \"x\": "),
       "reconstruct --rig rig.json --obs " + walk_take + " --out out",
       1,
       {"rig.json:line ", "number overflow"}},
      {"RigDuplicateCamera",
       json_edit(rig, "rig.json", [](nlohmann::json& j) { j["cameras"][1]["name"] = "cam01"; }),
       "reconstruct --rig rig.json --obs " + walk_take + " --out out",
       1,
       {"rig.json:cameras[1].name: camera name 'cam01' used twice"}},
      {"RigCameraAtAMarker",
       camera_at_marker,
       "simulate --scenario scenario.json --out out",
       0,
       {"camera cam01 is inside the capture volume", "camera cam01 sees no marker"}},
      // --- model JSON and subject.json (through ik).
      {"ModelEmpty",
       text("model.json", ""),
       ik + "model.json",
       1,
       {"model.json:line 1, column 1: invalid JSON"}},
      {"ModelTruncated",
       head(model, "model.json", 0.5),
       ik + "model.json",
       1,
       {"model.json:line ", "invalid JSON"}},
      {"ModelInfinity",
       replace(model, "model.json", "\"radius_m\": ", "\"radius_m\": -1e999, \"x\": "),
       ik + "model.json",
       1,
       {"model.json:line ", "number overflow"}},
      {"ModelChainWithACycle",
       json_edit(model, "model.json",
                 [](nlohmann::json& j) { j["joints"][0]["parent"] = j["joints"][3]["name"]; }),
       ik + "model.json",
       1,
       {"model.json:joints[0].parent: parent 'neck'"}},
      {"ModelDuplicateJoint",
       json_edit(model, "model.json",
                 [](nlohmann::json& j) { j["joints"][3]["name"] = j["joints"][2]["name"]; }),
       ik + "model.json",
       1,
       {"model.json:joints[3].name: joint name 'thorax' used twice"}},
      {"ModelDuplicateMarker",
       json_edit(model, "model.json",
                 [](nlohmann::json& j) { j["markers"][1]["name"] = j["markers"][0]["name"]; }),
       ik + "model.json",
       1,
       {"model.json:markers", "marker 'LFHD' used twice"}},
      {"ModelUnknownSegment",
       json_edit(model, "model.json", [](nlohmann::json& j) { j["markers"][1]["segment"] = "tail"; }),
       ik + "model.json",
       1,
       {"model.json:markers[1]", "tail"}},
      {"SubjectJsonTruncated",
       head(model, "subject.json", 0.9),
       ik + "subject.json",
       1,
       {"subject.json:line ", "invalid JSON"}},
      // --- scenario JSON.
      {"ScenarioEmpty",
       text("s.json", ""),
       "simulate --scenario s.json --out out",
       1,
       {"s.json:line 1, column 1"}},
      {"ScenarioTruncated",
       head(scenario, "s.json", 0.5),
       "simulate --scenario s.json --out out",
       1,
       {"s.json:line ", "invalid JSON"}},
      {"ScenarioUnknownKey",
       replace(scenario, "s.json", "\"num_cameras\"", "\"num_camera\""),
       "simulate --scenario s.json --out out",
       1,
       {"s.json:rig.num_camera: unknown key 'num_camera'"}},
      {"ScenarioInfinity",
       replace(scenario, "s.json", "\"num_frames\": 120", "\"num_frames\": 1e999"),
       "simulate --scenario s.json --out out",
       1,
       {"s.json:line ", "number overflow"}},
      {"ScenarioNegativeDuration",
       replace(scenario, "s.json", "\"duration_s\": 0.25", "\"duration_s\": -0.25"),
       "simulate --scenario s.json --out out",
       1,
       {"s.json:takes[0].motion: motion duration must be positive, got -0.25"}},
      // --- obs.csv + take.json (through reconstruct).
      {"ObsCsvEmpty",
       take_with(text("take/obs.csv", ""), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 1: empty file"}},
      {"ObsCsvTruncated",
       take_with(head(obs, "take/obs.csv", 0.5), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line "}},
      {"ObsCsvNan",
       take_with(field(obs, "take/obs.csv", 3, 2, "nan"), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 3, column 'x_px': expected a finite number, found 'nan'"}},
      {"ObsCsvInfinity",
       take_with(field(obs, "take/obs.csv", 3, 3, "inf"), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 3, column 'y_px': expected a finite number, found 'inf'"}},
      {"ObsCsvNanWeight",
       take_with(field(obs, "take/obs.csv", 3, 5, "nan"), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 3, column 'weight'"}},
      {"ObsCsvUnknownCamera",
       take_with(field(obs, "take/obs.csv", 3, 1, "cam99"), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 3, column 'camera': unknown camera 'cam99'"}},
      {"ObsCsvFrameBeyondNumFrames",
       take_with(field(obs, "take/obs.csv", 3, 0, "500"), true),
       reconstruct + "take --out out",
       1,
       {"take/obs.csv:line 3", "500"}},
      {"TakeJsonEmpty",
       take_with(text("take/take.json", ""), false),
       reconstruct + "take --out out",
       1,
       {"take/take.json:line 1, column 1"}},
      {"TakeJsonTruncated",
       take_with(head(take_json, "take/take.json", 0.5), false),
       reconstruct + "take --out out",
       1,
       {"take/take.json:line ", "invalid JSON"}},
      {"TakeJsonInfiniteRate",
       take_with(
           replace(take_json, "take/take.json", "\"frame_rate_hz\": ", "\"frame_rate_hz\": 1e999, \"x\": "),
           false),
       reconstruct + "take --out out",
       1,
       {"take/take.json:line ", "number overflow"}},
      {"TakeJsonCameraTheRigLacks",
       take_with(
           json_edit(take_json, "take/take.json", [](nlohmann::json& j) { j["cameras"].push_back("cam99"); }),
           false),
       reconstruct + "take --out out",
       1,
       {"take", "cam99"}},
      {"TakeAtAnotherFrameRateThanTheStatic",
       take_with(json_edit(take_json, "take/take.json", [](nlohmann::json& j) { j["frame_rate_hz"] = 60; }),
                 false),
       reconstruct + "take --static {session}/takes/static --model {session}/truth/model.json --out out",
       1,
       {"take.json: frame rate 120 Hz differs from the take's 60 Hz (take)"}},
      {"MarkerSeenByOneCamera",
       one_camera_marker,
       reconstruct + "take --labelled --out out",
       0,
       {"\"name\": \"LFHD\""},
       "out",
       false,
       [](const fs::path& dir) {
         // Not triangulated in any frame, and counted so in the report.
         for (const nlohmann::json& marker : ReadJson(dir / "out" / "report.json")["markers"])
           if (marker["name"] == "LFHD") {
             EXPECT_EQ(marker["frames_present"], 0) << marker.dump();
           }
       }},
      // --- Stages on inputs they cannot use.
      {"DisconnectedCameraGraph",
       disconnected_wand,
       "calibrate --wand wand --image-size 1920x1080 --no-figures --out out",
       1,
       {"(wand)", "the camera graph is not connected: cam03, cam04"}},
      {"StaticTrialThatMoves",
       nothing,
       "calibrate-subject --model {session}/truth/model.json --static {session}/takes/walk/truth/markers.c3d "
       "--out out",
       1,
       {"takes/walk/truth/markers.c3d: the subject moves: "}},
      {"UnknownMarkers",
       edit(markers_csv, "m.csv", [](std::string t) { return ReplaceAll(t, ",LFHD,", ",XXXX,"); }),
       "ik --model {session}/truth/model.json --markers m.csv --rate 120 --out out",
       0,
       {"m.csv: warning: model markers the take lacks: LFHD", "\"num_unused_file_markers\": 1"}},
      // --- path.csv (through the viewer's export).
      {"PathCsvNotMonotone",
       replace([] { return Session() / "path.csv"; }, "path.csv", "\n2,2\n", "\n2,0\n"),
       "view {session}/takes/walk/truth/markers.c3d {session}/takes/walk/truth/markers.c3d --path path.csv "
       "--export out.html",
       1,
       {"path.csv:line 4", "monoton"},
       "out.html"},
      {"PathCsvEmpty", text("path.csv", ""), view_path, 1, {"path.csv:line 1: empty file"}, "out.html"},
      {"PathCsvTruncated", head(path_csv, "path.csv", 0.5), view_path, 1, {"path.csv:line "}, "out.html"},
      // --- Retrieval: the index, templates, all pairs.
      {"IndexBinEmpty",
       text("idx/index.bin", ""),
       "index query idx --example {session}/takes/walk/truth/motion.bvh --out out",
       1,
       {"idx/index.bin: byte 0: not a mocap index"}},
      {"IndexBinNotAnIndex",
       text("idx/index.bin", "MOCAPMAT\x01\x00\x00\x00"),
       "index query idx --example {session}/takes/walk/truth/motion.bvh --out out",
       1,
       {"idx/index.bin: byte 0: not a mocap index"}},
      {"IndexDatabaseIsAFile",
       nothing,
       "index build {session}/takes/walk/truth/motion.bvh --out out",
       1,
       {"motion.bvh: not a folder"}},
      {"IndexDatabaseWithoutMotions",
       [](const fs::path& dir) { fs::create_directories(dir / "db"); },
       "index build db --out out",
       1,
       {"db: no motion could be indexed (0 motion files found)"}},
      {"TemplateJsonEmpty",
       text("t/template.json", ""),
       "templates search t {session}/takes/walk/truth --out out",
       1,
       {"t/template.json:line 1"}},
      {"TemplateJsonWrongFormat",
       text("t/template.json", R"({"format": "mocap-model/1"})"),
       "templates search t {session}/takes/walk/truth --out out",
       1,
       {"t/template.json:format: expected \"mocap-template/1\""}},
      {"AllpairsOneClip",
       nothing,
       "allpairs {session}/takes/walk/truth --out out",
       1,
       {"fewer than two clips to compare (2 motion files found)"}},
      // --- Calibration imports.
      {"QualisysEmpty",
       text("c.qca.txt", ""),
       "import-calib c.qca.txt --out rig.json",
       1,
       {"c.qca.txt:line 1: empty file (expected a QTM calibration, XML)"},
       "rig.json"},
      {"QualisysTruncated",
       head(qca, "c.qca.txt", 0.3),
       "import-calib c.qca.txt --out rig.json",
       1,
       {"c.qca.txt:line "},
       "rig.json",
       true},
      {"QualisysNan",
       replace(qca, "c.qca.txt", "focalLengthU=\"107599.671875\"", "focalLengthU=\"nan\""),
       "import-calib c.qca.txt --out rig.json",
       1,
       {"c.qca.txt:line 11, <camera> #1 <intrinsic>: attribute 'focalLengthU' is not finite: 'nan'"},
       "rig.json",
       true},
      {"TomlEmpty", text("c.toml", ""), "import-calib c.toml --out rig.json", 1, {"c.toml"}, "rig.json"},
      {"TomlTruncated",
       head(toml, "c.toml", 0.5),
       "import-calib c.toml --out rig.json",
       1,
       {"c.toml:"},
       "rig.json"},
      {"TomlNan",
       edit(toml, "c.toml",
            [](const std::string& t) { return WithFirstNumberAfter(t, "translation = [ ", "nan"); }),
       "import-calib c.toml --out rig.json",
       1,
       {"c.toml:line 8, cam01.translation[0]: not a finite number"},
       "rig.json"},
      {"TomlInfinity",
       edit(toml, "c.toml",
            [](const std::string& t) { return WithFirstNumberAfter(t, "translation = [ ", "inf"); }),
       "import-calib c.toml --out rig.json",
       1,
       {"c.toml:line 8, cam01.translation[0]: not a finite number"},
       "rig.json"},
      // --- OpenPose JSON.
      {"OpenPoseEmpty",
       text("op/f_000000000000_keypoints.json", ""),
       openpose,
       1,
       {"f_000000000000_keypoints.json"}},
      {"OpenPoseTruncated",
       text("op/f_000000000000_keypoints.json", keypoints + "100, 200"),
       openpose,
       1,
       {"f_000000000000_keypoints.json:line 1", "invalid JSON"}},
      {"OpenPoseInfinity",
       text("op/f_000000000000_keypoints.json", keypoints + "1e999, 200, 0.9]}]}"),
       openpose,
       1,
       {"f_000000000000_keypoints.json:line 1", "number overflow"}},
      {"OpenPoseShortKeypoints",
       text("op/f_000000000000_keypoints.json", keypoints + "100, 200, 0.9, 5]}]}"),
       openpose,
       1,
       {"f_000000000000_keypoints.json:people[0].pose_keypoints_2d"}},
      // --- OpenSim model.
      {"OsimEmpty",
       text("m.osim", ""),
       "import-model m.osim --out m.json",
       1,
       {"m.osim:line 1: empty file (expected an OpenSim XML document)"},
       "m.json"},
      {"OsimTruncated",
       head(osim, "m.osim", 0.05),
       "import-model m.osim --out m.json",
       1,
       {"m.osim:line ", "XML"},
       "m.json",
       true},
      // --- PNG (through detect).
      {"PngEmpty", text("images/cam01/0.png", ""), detect, 1, {"images/cam01/0.png"}},
      {"PngTruncated",
       text("images/cam01/0.png", OnePixelPng().substr(0, 40)),
       detect,
       1,
       {"images/cam01/0.png"}},
      {"PngOfTheWrongSize",
       text("images/cam01/0.png", OnePixelPng()),
       detect,
       1,
       {"images/cam01/0.png", "1920"}},
      // --- Files and folders.
      {"InputFileIsAFolder", folder("m.c3d"), "convert m.c3d out.trc", 1, {"m.c3d: is a folder"}, "out.trc"},
      {"OutputFileIsAFolder",
       folder("out.trc"),
       "convert {session}/takes/walk/truth/markers.c3d out.trc",
       1,
       {"out.trc: cannot rename the temporary file into place: Is a directory"},
       "out.trc"},
      {"OutputFolderCannotBeWritten",
       text("blocker", "a file, not a folder\n"),
       reconstruct + walk_take + " --out blocker/out",
       1,
       {"error: blocker/out: cannot create directories: Not a directory"},
       "blocker/out"},
      {"MissingInputFile", nothing, "convert no_such.c3d out.trc", 1, {"no_such.c3d"}, "out.trc"},
      // --- Bad command-line values.
      {"UnknownOutputExtension",
       nothing,
       "convert {session}/takes/walk/truth/markers.c3d out.xyz",
       2,
       {"usage error", ".xyz"},
       "out.xyz"},
      {"NonPositiveMinCameras",
       nothing,
       reconstruct + walk_take + " --labelled --min-cameras 0 --out out",
       2,
       {"usage error", "min"}},
  };
}

}  // namespace
}  // namespace mocap
