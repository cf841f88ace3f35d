#include "core/io/openpose_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"

namespace mocap {

const std::vector<std::string>& OpenPoseKeypointNames(const std::string& table_name) {
  static const std::vector<std::string> body25b = {
      "Nose",   "LEye",    "REye",      "LEar",  "REar",    "LShoulder", "RShoulder", "LElbow", "RElbow",
      "LWrist", "RWrist",  "LHip",      "RHip",  "LKnee",   "RKnee",     "LAnkle",    "RAnkle", "Neck",
      "Head",   "LBigToe", "LSmallToe", "LHeel", "RBigToe", "RSmallToe", "RHeel"};
  static const std::vector<std::string> body25 = {
      "Nose", "Neck",    "RShoulder", "RElbow", "RWrist",  "LShoulder", "LElbow", "LWrist", "MidHip",
      "RHip", "RKnee",   "RAnkle",    "LHip",   "LKnee",   "LAnkle",    "REye",   "LEye",   "REar",
      "LEar", "LBigToe", "LSmallToe", "LHeel",  "RBigToe", "RSmallToe", "RHeel"};
  if (table_name == "body25b") return body25b;
  if (table_name == "body25") return body25;
  MOCAP_CHECK(false, "unknown keypoint table '" << table_name << "' (known: body25b, body25)");
  return body25b;  // Not reached.
}

void OpenPoseImportOptions::Check() const {
  OpenPoseKeypointNames(names);
  MOCAP_CHECK(person >= 0, "person must be >= 0, got " << person);
  MOCAP_CHECK(frame_rate_hz > 0 && std::isfinite(frame_rate_hz),
              "frame_rate_hz must be positive, got " << frame_rate_hz);
}

std::vector<Observation2d> ParseOpenPoseFrame(const std::string& source_name, const std::string& text,
                                              int num_keypoints, int person, int camera) {
  const nlohmann::json json = ParseJson(source_name, text);
  const JsonCursor root(json, source_name);
  if (!json.is_object()) root.Fail("expected an object with \"people\"");
  const JsonCursor people = root["people"];
  if (!people.value().is_array()) people.Fail("expected an array of people");
  if (static_cast<int>(people.Size()) <= person) return {};
  const JsonCursor entry = people[static_cast<std::size_t>(person)];
  // Pose2Sim's association writes an empty person ({}) where a camera did not see the one it tracks.
  if (entry.value().is_object() && entry.value().empty()) return {};
  const JsonCursor keypoints = entry["pose_keypoints_2d"];
  if (!keypoints.value().is_array()) keypoints.Fail("expected an array of x, y, confidence triples");
  if (keypoints.Size() != 3 * static_cast<std::size_t>(num_keypoints)) {
    keypoints.Fail("expected " + std::to_string(3 * num_keypoints) + " numbers (" +
                   std::to_string(num_keypoints) + " keypoints x (x, y, confidence)), got " +
                   std::to_string(keypoints.Size()));
  }
  std::vector<Observation2d> observations;
  for (int k = 0; k < num_keypoints; ++k) {
    const double x = keypoints[3 * k].Double();
    const double y = keypoints[3 * k + 1].Double();
    const JsonCursor c = keypoints[3 * k + 2];
    const double confidence = c.Double();
    if (confidence < 0 || confidence > 1) c.Fail("expected a confidence in [0, 1]");
    if (confidence == 0) continue;  // OpenPose's "not found".
    Observation2d o;
    o.pixel_px = {x, y};
    o.label = k;
    o.camera = static_cast<std::uint16_t>(camera);
    o.weight = static_cast<float>(confidence);
    observations.push_back(o);
  }
  return observations;
}

Take ReadOpenPoseTake(const std::vector<OpenPoseCamera>& cameras, const OpenPoseImportOptions& options) {
  options.Check();
  const std::vector<std::string>& names = OpenPoseKeypointNames(options.names);
  MOCAP_CHECK(!cameras.empty(), "no camera given");
  MOCAP_CHECK(cameras.size() <= 65535, "too many cameras: " << cameras.size());
  Take take;
  take.frame_rate_hz = options.frame_rate_hz;
  for (const std::string& name : names) take.AddLabel(name);
  std::set<std::string> seen;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    MOCAP_CHECK(!cameras[c].name.empty(), "camera " << c << " has an empty name");
    MOCAP_CHECK(seen.insert(cameras[c].name).second, "camera '" << cameras[c].name << "' given twice");
    take.cameras.push_back(cameras[c].name);
  }
  std::vector<std::vector<std::filesystem::path>> files(cameras.size());
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const std::filesystem::path folder(cameras[c].folder);
    if (!std::filesystem::is_directory(folder)) throw Error(cameras[c].folder, "", "not a folder");
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".json") files[c].push_back(entry.path());
    }
    if (files[c].empty()) throw Error(cameras[c].folder, "", "no *.json keypoint files");
    std::sort(files[c].begin(), files[c].end());
    take.num_frames = std::max(take.num_frames, static_cast<int>(files[c].size()));
  }
  // Frames outer, cameras inner, so that observations are added in frame order and sorted by camera.
  for (int frame = 0; frame < take.num_frames; ++frame) {
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      if (frame >= static_cast<int>(files[c].size())) continue;
      const std::string path = files[c][frame].string();
      for (const Observation2d& o :
           ParseOpenPoseFrame(path, ReadFileToString(path), static_cast<int>(names.size()), options.person,
                              static_cast<int>(c))) {
        take.observations.Add(frame, o);
      }
    }
  }
  take.Check();
  return take;
}

}  // namespace mocap
