#include "apps/compare_input.h"

#include <filesystem>

#include "apps/exit_status.h"
#include "apps/marker_file.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/model_json.h"
#include "core/io/motion_csv.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;

bool IsMarkerFile(const std::string& path) {
  const std::string ext = LowerCaseExtension(path);
  if (ext == ".c3d" || ext == ".trc") return true;
  return ext == ".csv" && fs::path(path).filename() != "angles.csv";
}

CompareInput ReadJointAngles(const std::string& path, const CompareInputOptions& options) {
  const fs::path folder = fs::path(path).parent_path();
  const fs::path root = folder / "root.csv", report_path = folder / "report.json";
  std::string model_path = options.model;
  double rate_hz = options.rate_hz;
  if ((model_path.empty() || rate_hz <= 0) && fs::exists(report_path)) {
    const nlohmann::json report = ReadJsonFile(report_path.string());
    if (model_path.empty() && report.contains("model") && report["model"].is_string())
      model_path = report["model"].get<std::string>();
    if (rate_hz <= 0 && report.contains("frame_rate_hz") && report["frame_rate_hz"].is_number())
      rate_hz = report["frame_rate_hz"].get<double>();
  }
  if (model_path.empty())
    throw Error(path, "",
                "joint angles need their model: pass --model (no ik report.json beside it names one)");
  if (!(rate_hz > 0))
    throw Error(path, "",
                "joint angles store no frame rate: pass --rate (no ik report.json beside it has one)");
  CompareInput input;
  input.kind = CompareInput::Kind::kJointAngles;
  MotionFile file;
  file.model = ReadModelJson(model_path);
  file.motion = ReadMotionCsv(path, root.string(), file.model.JointNames(), rate_hz);
  input.features = WithInputContext(path, "", [&] { return ComputePoseFeatures(file.model, file.motion); });
  input.motion = std::move(file);
  return input;
}

}  // namespace

const char* CompareInputKindName(CompareInput::Kind kind) {
  switch (kind) {
    case CompareInput::Kind::kMotion:
      return "motion";
    case CompareInput::Kind::kJointAngles:
      return "joint angles";
    case CompareInput::Kind::kMarkers:
      return "markers";
  }
  return "?";
}

CompareInput ReadCompareInput(const std::string& path, const CompareInputOptions& options) {
  if (fs::path(path).filename() == "angles.csv") return ReadJointAngles(path, options);
  if (IsMarkerFile(path)) {
    CompareInput input;
    input.kind = CompareInput::Kind::kMarkers;
    const MarkerTrajectories markers = ReadMarkerFile(path, options.rate_hz);
    if (markers.NumFrames() == 0) throw Error(path, "", "empty marker take (no frames)");
    input.features = WithInputContext(path, "", [&] { return MarkerPoseFeatures(markers, &input.markers); });
    return input;
  }
  CompareInput input;
  input.motion = ReadMotionFile(path, options.skeleton);
  if (input.motion->motion.NumFrames() == 0) throw Error(path, "", "empty motion (no frames)");
  input.features = WithInputContext(
      path, "", [&] { return ComputePoseFeatures(input.motion->model, input.motion->motion); });
  return input;
}

void CheckCostApplies(const CompareInput& input, const std::string& cost) {
  if (!input.HasRotations() && cost != "points")
    throw UsageError("marker takes have no joint rotations, which d^q compares: use --cost points (d^p)");
}

void KeepSharedMarkers(CompareInput& a, CompareInput& b, const std::string& b_path) {
  std::vector<int> ia, ib;
  for (int j = 0; j < a.features.NumJoints(); ++j) {
    for (int k = 0; k < b.features.NumJoints(); ++k) {
      if (a.features.joint_names[j] == b.features.joint_names[k]) {
        ia.push_back(j);
        ib.push_back(k);
        break;
      }
    }
  }
  if (ia.empty()) {
    throw Error(b_path, "",
                "the two marker takes share no marker name (A has " + std::to_string(a.features.NumJoints()) +
                    " markers, B " + std::to_string(b.features.NumJoints()) + ")");
  }
  a.features = SelectJoints(a.features, ia);
  b.features = SelectJoints(b.features, ib);
}

}  // namespace mocap::apps
