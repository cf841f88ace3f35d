// mocap view PATH... [--path path.csv] [--rig rig.json] [--model model.json] [--up z] [--bvh-unit U]
// [--rate-hz HZ] [--port N] [--export FILE.html [--export-max-mib N]]:
// the browser viewer (viewer/, bundled at build time into viewer_bundle.cc) served on 127.0.0.1 with the
// takes it was given, or written as one self-contained page.
//
// PATH is a marker file (.c3d, .trc, markers.csv), a motion file (.bvh, .amc, angles.csv with root.csv beside
// it and --model), a stage folder holding such files under their fixed names (markers.c3d, motion.bvh, ...)
// or a pipeline output folder (takes/<take>/{reconstruct,ik}/, compare/<a>__<b>_<cost>/{path.csv,cost.png},
// calibration/rig.json, subject/subject.json). Routes (all GET, JSON unless named):
//   /                                  the page (viewer/index.html with the bundle)
//   /viewer.js                         the bundle
//   /api/index                         takes (names, rates, frame counts, marker names with their segment,
//                                      joints with their parents), comparisons (A, B, path, and per path
//                                      cell the overlay's alignment [theta_rad, x0_m, z0_m] of B onto A,
//                                      apps/view_alignment.h, when both have the same skeleton), the rig's
//                                      cameras
//   /api/take/<id>/frames?first=F&count=N
//                                      frames [F, F + N): "markers" x,y,z per marker per frame (metres, null
//                                      when missing), "residuals_m" (null when unknown or missing), "joints"
//                                      x,y,z per joint per frame (forward kinematics of the motion),
//                                      "joint_rotations" x,y,z,w per joint per frame: the rotation
//                                      world_from_segment of each joint's frame (its axes in the world),
//                                      "ghosts" per frame [x,y,z, ...] of the reconstruction's unnamed
//                                      points (ghosts.csv of a reconstruct folder) when the take has them
//   /api/take/<id>/angles?joint=J     joint J's local rotation over the whole take as Cardan angles in
//                                      kCurveOrder (core/euler_angles.h), degrees: "angles_deg" [3][frames]
//   /api/comparison/<id>/cost.png      the comparison's cost matrix figure
//   /files/<root>/<relative path>      a file under the <root>-th folder given (files given: their folder is
//                                      not a root); `..` segments, and paths that resolve (symlinks
//                                      followed) outside the root are refused with 403.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/marker_file.h"
#include "apps/view_alignment.h"
#include "core/error.h"
#include "core/euler_angles.h"
#include "core/forward_kinematics.h"
#include "core/io/bvh.h"
#include "core/io/csv.h"
#include "core/io/dtw_path_csv.h"
#include "core/io/file_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"
#include "core/io/motion_file.h"
#include "core/io/rig_json.h"

// Last: through <resolv.h> it defines the macro _res, a parameter name inside Eigen.
#include <httplib.h>

namespace mocap::apps {

// viewer_bundle.cc, written by viewer/build.mjs at build time.
extern const char kViewerScript[];
extern const char kViewerPage[];

namespace {

namespace fs = std::filesystem;

// The viewport of the cost matrix panel in cost.png, as fractions of the figure (x from the left, y from the
// bottom): kImageViewport of apps/plot.cc, whose window is [-0.5, N_B - 0.5] x [-0.5, N_A - 0.5]
// (apps/cost_matrix_image.h). The page puts its cursor on the current cell with it.
constexpr double kCostPlotViewport[4] = {0.11, 0.80, 0.11, 0.91};

struct ViewArgs {
  std::vector<std::string> paths;
  std::string path_csv, rig, model, export_html;
  double rate_hz = 120;
  std::string bvh_unit = "cmu";
  std::string up =
      "y";  // Of marker files; "z": rotated into the project's Y-up world, as mocap convert --up z.
  // Above this an exported page is refused: browsers open larger files slowly or not at all, and a page to
  // share should stay small.
  double export_max_mib = 64;
  int port = 8080;
};

struct ViewTake {
  std::string name, source;
  double frame_rate_hz = 0;
  int num_frames = 0;
  std::optional<MarkerTrajectories> markers;
  std::optional<MarkerTrajectories> ghosts;  // ghosts.csv of mocap reconstruct --model, beside the markers.
  int max_ghosts_per_frame = 0;
  std::vector<std::string> marker_segments;  // Per marker, "" when unknown.
  std::vector<std::string> joint_names;
  std::vector<int> joint_parents;
  std::vector<float> joints;           // Frame-major, x,y,z per joint.
  std::vector<float> joint_rotations;  // Frame-major, x,y,z,w of world_from_segment per joint.
  std::optional<Motion> motion;
};

// The order of the page's joint-angle curves: flexion, ab-adduction, axial rotation in the full-body model's
// joint frames (core/euler_angles.h).
const EulerOrder kCurveOrder = {0, 2, 1};

struct ViewComparison {
  std::string name;
  int a = 0, b = 1;
  std::vector<std::pair<int, int>> path;
  fs::path cost_png;  // Empty when there is none.
  fs::path path_csv;
  std::vector<PlanarAlignment> alignment;  // Per path cell; empty without two motions of one skeleton.
};

struct ViewData {
  std::vector<fs::path> roots;  // Canonical.
  std::vector<ViewTake> takes;
  std::vector<ViewComparison> comparisons;
  std::optional<CameraRig> rig;
  std::optional<KinematicModel> model;  // For the markers' segments.
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void RequireExists(const fs::path& path) {
  if (!fs::exists(path)) throw Error(path.string(), "", "no such file or folder");
}

// --up z: Z-up markers rotated into the project's Y-up world, as mocap convert --up z.
void ToYUp(MarkerTrajectories& markers, const ViewArgs& args) {
  if (args.up != "z") return;
  const Eigen::Quaterniond y_up_from_z_up(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));
  for (int f = 0; f < markers.NumFrames(); ++f)
    for (int m = 0; m < markers.NumMarkers(); ++m)
      if (auto& sample = markers.At(f, m))
        sample->position_in_world = y_up_from_z_up * sample->position_in_world;
}

void AddMarkers(ViewTake& take, const fs::path& path, const ViewArgs& args) {
  take.markers = ReadMarkerFile(path.string(), args.rate_hz);
  ToYUp(*take.markers, args);
  take.frame_rate_hz = take.markers->FrameRateHz();
  take.num_frames = std::max(take.num_frames, take.markers->NumFrames());
  take.source = take.source.empty() ? path.string() : take.source + ", " + path.string();
}

void AddMotion(ViewTake& take, const KinematicModel& model, const Motion& motion, const fs::path& path) {
  take.joint_names = model.JointNames();
  take.joint_parents.clear();
  for (int j = 0; j < model.NumJoints(); ++j) take.joint_parents.push_back(model.joint(j).parent);
  const std::size_t num_joints = model.NumJoints();
  take.joints.assign(motion.NumFrames() * num_joints * 3, 0.f);
  take.joint_rotations.assign(motion.NumFrames() * num_joints * 4, 0.f);
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::vector<Rigid3d> world_from_segment = SegmentPosesInWorld(model, motion, f);
    for (std::size_t j = 0; j < num_joints; ++j) {
      const Rigid3d& pose = world_from_segment[j];
      const std::size_t at = f * num_joints + j;
      for (int k = 0; k < 3; ++k) take.joints[at * 3 + k] = static_cast<float>(pose.translation[k]);
      const Eigen::Vector4d q = pose.rotation.normalized().coeffs();  // x, y, z, w.
      for (int k = 0; k < 4; ++k) take.joint_rotations[at * 4 + k] = static_cast<float>(q[k]);
    }
  }
  take.motion = motion;
  if (take.frame_rate_hz <= 0) take.frame_rate_hz = motion.FrameRateHz();
  take.num_frames = std::max(take.num_frames, motion.NumFrames());
  take.source = take.source.empty() ? path.string() : take.source + ", " + path.string();
}

void AddMotionFile(ViewTake& take, const fs::path& path, const ViewArgs& args) {
  if (Lower(path.filename().string()) == "angles.csv") {
    if (args.model.empty()) throw UsageError(path.string() + ": angles.csv needs the model: give --model");
    const KinematicModel model = ReadModelJson(args.model);
    const fs::path root = path.parent_path() / "root.csv";
    RequireExists(root);
    const Motion motion = ReadMotionCsv(path.string(), root.string(), model.JointNames(),
                                        take.frame_rate_hz > 0 ? take.frame_rate_hz : args.rate_hz);
    AddMotion(take, model, motion, path);
    return;
  }
  static const std::map<std::string, double> kMetresPerUnit = {
      {"cmu", kCmuLengthToM}, {"m", 1}, {"cm", 0.01}, {"mm", 0.001}};
  const MotionFile file = LowerCaseExtension(path) == ".bvh"
                              ? ReadBvh(path.string(), {.length_to_m = kMetresPerUnit.at(args.bvh_unit)})
                              : ReadMotionFile(path.string());
  AddMotion(take, file.model, file.motion, path);
}

bool IsMarkerFile(const fs::path& path) {
  const std::string ext = LowerCaseExtension(path), name = Lower(path.filename().string());
  return ext == ".c3d" || ext == ".trc" || name == "markers.csv";
}

bool IsMotionFile(const fs::path& path) {
  const std::string ext = LowerCaseExtension(path), name = Lower(path.filename().string());
  return ext == ".bvh" || ext == ".amc" || name == "angles.csv";
}

// A stage folder: its markers (markers.c3d, else markers.trc, else markers.csv) and its motion (motion.bvh,
// else angles.csv). Returns false when it holds neither.
bool AddStageFolder(ViewTake& take, const fs::path& folder, const ViewArgs& args) {
  bool any = false;
  for (const char* name : {"markers.c3d", "markers.trc", "markers.csv"}) {
    if (fs::is_regular_file(folder / name)) {
      AddMarkers(take, folder / name, args);
      any = true;
      break;
    }
  }
  if (take.markers && fs::is_regular_file(folder / "ghosts.csv")) {
    take.ghosts =
        ReadMarkersCsv((folder / "ghosts.csv").string(), take.frame_rate_hz, take.markers->NumFrames());
    ToYUp(*take.ghosts, args);
    for (int f = 0; f < take.ghosts->NumFrames(); ++f) {
      int n = 0;
      for (int m = 0; m < take.ghosts->NumMarkers(); ++m) n += take.ghosts->At(f, m).has_value();
      take.max_ghosts_per_frame = std::max(take.max_ghosts_per_frame, n);
    }
  }
  if (fs::is_regular_file(folder / "motion.bvh")) {
    AddMotionFile(take, folder / "motion.bvh", args);
    any = true;
  } else if (fs::is_regular_file(folder / "angles.csv") && !args.model.empty()) {
    AddMotionFile(take, folder / "angles.csv", args);
    any = true;
  }
  return any;
}

std::optional<int> TakeIndex(const ViewData& data, const std::string& name) {
  for (std::size_t i = 0; i < data.takes.size(); ++i)
    if (data.takes[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

// A pipeline output folder: every take, every comparison, the rig and the subject.
void AddPipelineFolder(ViewData& data, const fs::path& folder, const ViewArgs& args) {
  if (!data.rig && fs::is_regular_file(folder / "calibration" / "rig.json"))
    data.rig = ReadRigJson((folder / "calibration" / "rig.json").string());
  if (!data.model && fs::is_regular_file(folder / "subject" / "subject.json"))
    data.model = ReadModelJson((folder / "subject" / "subject.json").string());
  std::vector<fs::path> take_folders;
  for (const fs::directory_entry& e : fs::directory_iterator(folder / "takes"))
    if (e.is_directory()) take_folders.push_back(e.path());
  std::sort(take_folders.begin(), take_folders.end());
  for (const fs::path& t : take_folders) {
    ViewTake take;
    take.name = t.filename().string();
    bool any = false;
    if (fs::is_directory(t / "reconstruct")) any |= AddStageFolder(take, t / "reconstruct", args);
    // The subject's own joints in metres from angles.csv + root.csv (the BVH beside them is in centimetres,
    // apps/ik_command.cc), at the markers' rate.
    const fs::path ik = t / "ik";
    if (data.model && fs::is_regular_file(ik / "angles.csv") && fs::is_regular_file(ik / "root.csv")) {
      const Motion motion =
          ReadMotionCsv((ik / "angles.csv").string(), (ik / "root.csv").string(), data.model->JointNames(),
                        take.frame_rate_hz > 0 ? take.frame_rate_hz : args.rate_hz);
      AddMotion(take, *data.model, motion, ik / "angles.csv");
      any = true;
    } else if (fs::is_directory(ik)) {
      any |= AddStageFolder(take, ik, args);
    }
    if (any) data.takes.push_back(std::move(take));
  }
  if (!fs::is_directory(folder / "compare")) return;
  std::vector<fs::path> compare_folders;
  for (const fs::directory_entry& e : fs::directory_iterator(folder / "compare"))
    if (e.is_directory() && fs::is_regular_file(e.path() / "path.csv")) compare_folders.push_back(e.path());
  std::sort(compare_folders.begin(), compare_folders.end());
  for (const fs::path& c : compare_folders) {
    // <a>__<b>_<cost>: the takes are the longest names that match.
    const std::string name = c.filename().string();
    const std::size_t sep = name.find("__");
    if (sep == std::string::npos) continue;
    const std::optional<int> a = TakeIndex(data, name.substr(0, sep));
    std::optional<int> b;
    for (std::size_t end = name.size(); end > sep + 2 && !b; --end)
      if (end == name.size() || name[end] == '_') b = TakeIndex(data, name.substr(sep + 2, end - sep - 2));
    if (!a || !b) continue;
    ViewComparison comparison{name, *a, *b, ReadDtwPathCsv(c / "path.csv"), {}, c / "path.csv", {}};
    if (fs::is_regular_file(c / "cost.png")) comparison.cost_png = c / "cost.png";
    data.comparisons.push_back(std::move(comparison));
  }
}

ViewData LoadViewData(const ViewArgs& args) {
  ViewData data;
  if (!args.rig.empty()) data.rig = ReadRigJson(args.rig);
  if (!args.model.empty()) data.model = ReadModelJson(args.model);
  for (const std::string& p : args.paths) {
    const fs::path path(p);
    RequireExists(path);
    if (fs::is_directory(path)) {
      data.roots.push_back(fs::weakly_canonical(path));
      if (fs::is_directory(path / "takes")) {
        AddPipelineFolder(data, path, args);
        continue;
      }
      ViewTake take;
      // A stage folder of a pipeline take (DIR/takes/<take>/ik) is named by its take.
      const fs::path folder = fs::weakly_canonical(path);
      const std::string stage = folder.filename().string();
      take.name = (stage == "ik" || stage == "reconstruct") && folder.has_parent_path()
                      ? folder.parent_path().filename().string()
                      : stage;
      if (!AddStageFolder(take, path, args))
        throw Error(p, "", "holds no marker file (markers.c3d, .trc, .csv), no motion.bvh and no takes/");
      data.takes.push_back(std::move(take));
      continue;
    }
    ViewTake take;
    take.name = path.stem().string();
    if (IsMarkerFile(path)) {
      AddMarkers(take, path, args);
    } else if (IsMotionFile(path)) {
      AddMotionFile(take, path, args);
    } else {
      throw UsageError(
          p + ": not a marker file (.c3d, .trc, markers.csv), a motion (.bvh, .amc, angles.csv) or a folder");
    }
    data.takes.push_back(std::move(take));
  }
  if (data.takes.empty()) throw Error(args.paths.front(), "", "no take to show");
  if (!args.path_csv.empty()) {
    RequireExists(args.path_csv);
    if (data.takes.size() < 2)
      throw UsageError("--path needs two takes, A and B, got " + std::to_string(data.takes.size()));
    ViewComparison comparison{fs::path(args.path_csv).parent_path().filename().string(),
                              0,
                              1,
                              ReadDtwPathCsv(args.path_csv),
                              {},
                              args.path_csv,
                              {}};
    const fs::path cost = fs::path(args.path_csv).parent_path() / "cost.png";
    if (fs::is_regular_file(cost)) comparison.cost_png = cost;
    data.comparisons.insert(data.comparisons.begin(), std::move(comparison));
  }
  for (const ViewComparison& c : data.comparisons) {
    const int na = data.takes[c.a].num_frames, nb = data.takes[c.b].num_frames;
    for (const auto& [a, b] : c.path)
      if (a < 0 || a >= na || b < 0 || b >= nb)
        throw Error(c.path_csv.string(), "",
                    "cell (" + std::to_string(a) + ", " + std::to_string(b) +
                        ") is outside the takes' frames (" + std::to_string(na) + ", " + std::to_string(nb) +
                        ")");
  }
  for (ViewComparison& c : data.comparisons) {
    const ViewTake &a = data.takes[c.a], &b = data.takes[c.b];
    if (a.joint_names.empty() || a.joint_names != b.joint_names) continue;
    try {
      c.alignment = AlignAlongPath(a.joints, b.joints, static_cast<int>(a.joint_names.size()), c.path);
    } catch (const std::invalid_argument&) {
      // A cell past a motion's frames (markers longer than the motion): no overlay alignment.
    }
  }
  for (ViewTake& take : data.takes) {
    if (!take.markers) continue;
    take.marker_segments.assign(take.markers->NumMarkers(), "");
    if (!data.model) continue;
    for (int m = 0; m < take.markers->NumMarkers(); ++m) {
      for (int i = 0; i < data.model->NumMarkers(); ++i)
        if (data.model->marker(i).name == take.markers->MarkerNames()[m])
          take.marker_segments[m] = data.model->joint(data.model->marker(i).segment).name;
    }
  }
  return data;
}

nlohmann::json IndexJson(const ViewData& data, bool embedded) {
  nlohmann::json takes = nlohmann::json::array();
  for (std::size_t i = 0; i < data.takes.size(); ++i) {
    const ViewTake& t = data.takes[i];
    nlohmann::json take = {{"id", i},
                           {"name", t.name},
                           {"source", t.source},
                           {"frame_rate_hz", t.frame_rate_hz},
                           {"num_frames", t.num_frames},
                           {"markers", nullptr},
                           {"skeleton", nullptr},
                           {"ghosts", nullptr}};
    if (t.ghosts) take["ghosts"] = {{"max_per_frame", t.max_ghosts_per_frame}};
    if (t.markers) take["markers"] = {{"names", t.markers->MarkerNames()}, {"segments", t.marker_segments}};
    if (!t.joint_names.empty()) take["skeleton"] = {{"joints", t.joint_names}, {"parents", t.joint_parents}};
    takes.push_back(take);
  }
  nlohmann::json comparisons = nlohmann::json::array();
  for (std::size_t i = 0; i < data.comparisons.size(); ++i) {
    const ViewComparison& c = data.comparisons[i];
    nlohmann::json path = nlohmann::json::array();
    for (const auto& [a, b] : c.path) path.push_back({a, b});
    nlohmann::json comparison = {{"id", i},
                                 {"name", c.name},
                                 {"a", c.a},
                                 {"b", c.b},
                                 {"path", path},
                                 {"cost_png", nullptr},
                                 {"alignment", nullptr}};
    if (!c.alignment.empty()) {
      // To 1e-6 rad and 1e-6 m: far below a pixel, and a fifth of the full precision's text.
      auto rounded = [](double v) { return std::round(v * 1e6) / 1e6; };
      nlohmann::json cells = nlohmann::json::array();
      for (const PlanarAlignment& t : c.alignment)
        cells.push_back({rounded(t.theta_rad), rounded(t.x0_m), rounded(t.z0_m)});
      comparison["alignment"] = cells;
    }
    if (!c.cost_png.empty() && !embedded)
      comparison["cost_png"] = "/api/comparison/" + std::to_string(i) + "/cost.png";
    comparisons.push_back(comparison);
  }
  nlohmann::json cameras = nlohmann::json::array();
  if (data.rig) {
    for (const Camera& cam : data.rig->cameras) {
      const Rigid3d world_from_cam = cam.cam_from_world.Inverse();
      const Eigen::Matrix3d r = world_from_cam.rotation.toRotationMatrix();
      cameras.push_back(
          {{"name", cam.name},
           {"centre_m",
            {world_from_cam.translation.x(), world_from_cam.translation.y(), world_from_cam.translation.z()}},
           {"world_from_cam_R",
            {{r(0, 0), r(0, 1), r(0, 2)}, {r(1, 0), r(1, 1), r(1, 2)}, {r(2, 0), r(2, 1), r(2, 2)}}},
           {"fx_px", cam.intrinsics[0]},
           {"fy_px", cam.intrinsics[1]},
           {"cx_px", cam.intrinsics[2]},
           {"cy_px", cam.intrinsics[3]},
           {"image_size_px", {cam.width_px, cam.height_px}}});
    }
  }
  return {{"format", "mocap-view/1"},
          {"takes", takes},
          {"comparisons", comparisons},
          {"cameras", cameras},
          {"cost_plot_viewport", kCostPlotViewport}};
}

void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.5g", v);
  out.append(buffer, n);
}

// Frames [first, first + count) of a take as JSON text (see the routes above); positions to 10 micrometres
// within a few metres of the origin (%.5g), which is far below what a screen shows.
std::string FramesJson(const ViewTake& t, int first, int count) {
  first = std::clamp(first, 0, t.num_frames);
  count = std::clamp(count, 0, t.num_frames - first);
  std::string out = "{\"first\":" + std::to_string(first) + ",\"count\":" + std::to_string(count);
  if (t.markers) {
    std::string residuals = ",\"residuals_m\":[";
    out += ",\"markers\":[";
    bool start = true;
    for (int f = first; f < first + count; ++f) {
      for (int m = 0; m < t.markers->NumMarkers(); ++m) {
        if (!start) {
          out += ',';
          residuals += ',';
        }
        start = false;
        const std::optional<MarkerSample>* s = f < t.markers->NumFrames() ? &t.markers->At(f, m) : nullptr;
        if (s && s->has_value()) {
          const Eigen::Vector3d& p = (*s)->position_in_world;
          AppendNumber(out, p.x());
          out += ',';
          AppendNumber(out, p.y());
          out += ',';
          AppendNumber(out, p.z());
          AppendNumber(residuals, (*s)->residual_m.value_or(NAN));
        } else {
          out += "null,null,null";
          residuals += "null";
        }
      }
    }
    out += "]" + residuals + "]";
  }
  if (t.ghosts) {
    out += ",\"ghosts\":[";
    for (int f = first; f < first + count; ++f) {
      out += f == first ? "[" : ",[";
      bool start = true;
      for (int m = 0; f < t.ghosts->NumFrames() && m < t.ghosts->NumMarkers(); ++m) {
        const std::optional<MarkerSample>& s = t.ghosts->At(f, m);
        if (!s) continue;
        for (int k = 0; k < 3; ++k) {
          if (!start) out += ',';
          start = false;
          AppendNumber(out, s->position_in_world[k]);
        }
      }
      out += "]";
    }
    out += "]";
  }
  if (!t.joint_names.empty()) {
    out += ",\"joints\":[";
    const std::size_t per_frame = t.joint_names.size() * 3;
    const int motion_frames = static_cast<int>(t.joints.size() / per_frame);
    for (int f = first; f < first + count; ++f) {
      for (std::size_t k = 0; k < per_frame; ++k) {
        if (f != first || k != 0) out += ',';
        AppendNumber(out, f < motion_frames ? t.joints[f * per_frame + k] : NAN);
      }
    }
    out += "],\"joint_rotations\":[";
    const std::size_t rotation_per_frame = t.joint_names.size() * 4;
    for (int f = first; f < first + count; ++f) {
      for (std::size_t k = 0; k < rotation_per_frame; ++k) {
        if (f != first || k != 0) out += ',';
        AppendNumber(out, f < motion_frames ? t.joint_rotations[f * rotation_per_frame + k] : NAN);
      }
    }
    out += "]";
  }
  return out + "}";
}

// A joint's curves (see the routes above) as JSON text.
std::string AnglesJson(const ViewTake& t, int joint) {
  std::string out = "{\"joint\":" + nlohmann::json(t.joint_names[joint]).dump() + ",\"order\":\"" +
                    EulerOrderName(kCurveOrder) + "\",\"angles_deg\":[";
  for (int k = 0; k < 3; ++k) {
    out += k ? ",[" : "[";
    for (int f = 0; f < t.motion->NumFrames(); ++f) {
      if (f) out += ',';
      AppendNumber(out,
                   EulerAnglesFromQuaternion(t.motion->LocalRotation(f, joint), kCurveOrder)[k] * 180 / M_PI);
    }
    out += "]";
  }
  return out + "]}";
}

// The file the URL path `relative` names under root, or std::nullopt when it is not under it: `..` segments
// are refused before anything is resolved, then symlinks are followed and the result must stay in root.
std::optional<fs::path> FileUnderRoot(const fs::path& root, const std::string& relative) {
  std::stringstream segments(relative);
  std::string segment;
  while (std::getline(segments, segment, '/'))
    if (segment == "..") return std::nullopt;
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(root / relative, error);
  if (error) return std::nullopt;
  const auto [root_end, unused] = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (root_end != root.end()) return std::nullopt;
  return resolved;
}

std::string ReadWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "", "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// `</` inside a <script> element would end it: JSON and JavaScript both read `<\/` as `</`.
std::string EscapeForScript(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string PageWith(const std::string& scripts) {
  std::string page = kViewerPage;
  const std::string marker = "<!--MOCAP_SCRIPT-->";
  const std::size_t at = page.find(marker);
  MOCAP_CHECK(at != std::string::npos, "viewer/index.html has no " << marker);
  return page.replace(at, marker.size(), scripts);
}

int Export(const ViewData& data, const std::string& out, double max_mib) {
  nlohmann::json embedded = IndexJson(data, true);
  for (std::size_t i = 0; i < data.comparisons.size(); ++i) {
    if (data.comparisons[i].cost_png.empty()) continue;
    embedded["comparisons"][i]["cost_png"] =
        "data:image/png;base64," + Base64(ReadWholeFile(data.comparisons[i].cost_png));
  }
  std::string frames = "[";
  for (std::size_t i = 0; i < data.takes.size(); ++i) {
    if (i) frames += ',';
    frames += FramesJson(data.takes[i], 0, data.takes[i].num_frames);
  }
  frames += "]";
  std::string angles = "[";
  for (std::size_t i = 0; i < data.takes.size(); ++i) {
    angles += i ? ",[" : "[";
    for (std::size_t j = 0; data.takes[i].motion && j < data.takes[i].joint_names.size(); ++j)
      angles += (j ? "," : "") + AnglesJson(data.takes[i], static_cast<int>(j));
    angles += "]";
  }
  angles += "]";
  const std::string scripts =
      "<script>window.MOCAP_EMBEDDED = {\"index\": " + EscapeForScript(embedded.dump()) +
      ", \"frames\": " + EscapeForScript(frames) + ", \"angles\": " + EscapeForScript(angles) +
      "};</script>\n<script>" + EscapeForScript(kViewerScript) + "</script>";
  const std::string page = PageWith(scripts);
  const double mib = static_cast<double>(page.size()) / (1 << 20);
  if (mib > max_mib) {
    std::ostringstream message;
    message.precision(3);
    message << out << ": the page would take " << mib << " MiB, over the limit of " << max_mib
            << " MiB (--export-max-mib): export shorter takes";
    throw Error(message.str());
  }
  WriteFileAtomically(out, page);
  std::cout << "wrote " << out << " (" << (page.size() + 1023) / 1024 << " KiB)\n";
  return kExitSuccess;
}

int Serve(const std::shared_ptr<const ViewData>& data, int port) {
  httplib::Server server;
  // The index is asked for before the bundle is loaded and run, so that both happen at once: the cold start
  // (docs/BENCHMARKS.md).
  const std::string page = PageWith(
      "<script>window.MOCAP_INDEX_REQUEST = fetch('/api/index').then((r) => r.ok ? r.json() : "
      "Promise.reject(new Error('/api/index: HTTP ' + r.status)));</script>\n"
      "<script src=\"/viewer.js\"></script>");
  const std::string index = IndexJson(*data, false).dump();
  server.Get("/", [page](const httplib::Request&, httplib::Response& res) {
    res.set_content(page, "text/html; charset=utf-8");
  });
  server.Get("/viewer.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kViewerScript, "text/javascript; charset=utf-8");
  });
  server.Get("/api/index", [index](const httplib::Request&, httplib::Response& res) {
    res.set_content(index, "application/json");
  });
  server.Get(R"(/api/take/(\d+)/frames)", [data](const httplib::Request& req, httplib::Response& res) {
    const std::size_t id = std::stoul(req.matches[1]);
    if (id >= data->takes.size()) {
      res.status = 404;
      return;
    }
    int first = 0, count = 0;
    try {
      first = std::stoi(req.get_param_value("first"));
      count = std::stoi(req.get_param_value("count"));
    } catch (const std::exception&) {
      res.status = 400;
      res.set_content("first and count must be integers", "text/plain");
      return;
    }
    res.set_content(FramesJson(data->takes[id], first, count), "application/json");
  });
  server.Get(R"(/api/take/(\d+)/angles)", [data](const httplib::Request& req, httplib::Response& res) {
    const std::size_t id = std::stoul(req.matches[1]);
    int joint = -1;
    try {
      joint = std::stoi(req.get_param_value("joint"));
    } catch (const std::exception&) {
    }
    if (id >= data->takes.size() || !data->takes[id].motion || joint < 0 ||
        joint >= static_cast<int>(data->takes[id].joint_names.size())) {
      res.status = 404;
      return;
    }
    res.set_content(AnglesJson(data->takes[id], joint), "application/json");
  });
  server.Get(R"(/api/comparison/(\d+)/cost.png)",
             [data](const httplib::Request& req, httplib::Response& res) {
               const std::size_t id = std::stoul(req.matches[1]);
               if (id >= data->comparisons.size() || data->comparisons[id].cost_png.empty()) {
                 res.status = 404;
                 return;
               }
               res.set_content(ReadWholeFile(data->comparisons[id].cost_png), "image/png");
             });
  server.Get(R"(/files/(\d+)/(.*))", [data](const httplib::Request& req, httplib::Response& res) {
    const std::size_t root = std::stoul(req.matches[1]);
    if (root >= data->roots.size()) {
      res.status = 404;
      return;
    }
    const std::optional<fs::path> file = FileUnderRoot(data->roots[root], req.matches[2]);
    if (!file) {
      res.status = 403;
      res.set_content("outside the folders given to mocap view", "text/plain");
      return;
    }
    if (!fs::is_regular_file(*file)) {
      res.status = 404;
      return;
    }
    const std::string ext = LowerCaseExtension(*file);
    const char* type = ext == ".png"    ? "image/png"
                       : ext == ".json" ? "application/json"
                       : ext == ".html" ? "text/html"
                                        : "text/plain";
    res.set_content(ReadWholeFile(*file), type);
  });
  if (port == 0) {
    port = server.bind_to_any_port("127.0.0.1");
    if (port < 0) throw Error("127.0.0.1", "", "cannot listen on any port");
  } else if (!server.bind_to_port("127.0.0.1", port)) {
    throw Error("127.0.0.1:" + std::to_string(port), "", "cannot listen on this port (in use?)");
  }
  std::cout << "mocap view: " << data->takes.size() << " takes, " << data->comparisons.size()
            << " comparisons, serving http://127.0.0.1:" << port << "/ (Ctrl-C to stop)" << std::endl;
  server.listen_after_bind();
  return kExitSuccess;
}

}  // namespace

Command ViewCommand() {
  return {"view",
          "The browser viewer: 3-D playback of markers, skeletons and cameras, two takes synced by a path",
          [](CLI::App& app) {
            auto args = std::make_shared<ViewArgs>();
            app.add_option("paths", args->paths,
                           "Marker files (.c3d, .trc, markers.csv), motions (.bvh, .amc, angles.csv), stage "
                           "folders or pipeline output folders")
                ->required();
            app.add_option("--path", args->path_csv,
                           "A DTW path (path.csv: a_frame,b_frame) from the first take to the second");
            app.add_option("--rig", args->rig, "The cameras to draw (rig.json)");
            app.add_option("--model", args->model,
                           "The model (model.json) of angles.csv motions; colours markers by segment");
            app.add_option("--rate-hz", args->rate_hz, "Frame rate of markers.csv and angles.csv files")
                ->capture_default_str()
                ->check(CLI::PositiveNumber);
            app.add_option("--bvh-unit", args->bvh_unit,
                           "Length unit of .bvh files: cmu (0.056444 m), m, cm, mm")
                ->capture_default_str()
                ->check(CLI::IsMember({"cmu", "m", "cm", "mm"}));
            app.add_option("--up", args->up, "Up axis of the marker files (z: rotated to Y up)")
                ->capture_default_str()
                ->check(CLI::IsMember({"y", "z"}));
            app.add_option("--port", args->port, "Port on 127.0.0.1 (0: any free port)")
                ->capture_default_str()
                ->check(CLI::Range(0, 65535));
            app.add_option("--export", args->export_html,
                           "Write one self-contained page with the data embedded instead of serving");
            app.add_option("--export-max-mib", args->export_max_mib, "The largest page --export writes (MiB)")
                ->capture_default_str()
                ->check(CLI::PositiveNumber);
            return [args]() {
              auto data = std::make_shared<const ViewData>(LoadViewData(*args));
              if (!args->export_html.empty()) return Export(*data, args->export_html, args->export_max_mib);
              return Serve(data, args->port);
            };
          }};
}

}  // namespace mocap::apps
