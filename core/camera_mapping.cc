#include "core/camera_mapping.h"

#include "core/error.h"

namespace mocap {

namespace {

std::string List(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "'" : ", '") + name + "'";
  return out;
}

}  // namespace

CameraMapping MapTakeOntoRig(const std::vector<std::string>& take_cameras, const CameraRig& rig,
                             const std::string& take_name, MissingRigCameras missing) {
  CameraMapping mapping;
  mapping.take_from_rig.assign(rig.NumCameras(), -1);
  std::vector<std::string> unknown;
  for (int t = 0; t < static_cast<int>(take_cameras.size()); ++t) {
    const std::optional<int> r = rig.IndexOf(take_cameras[t]);
    mapping.rig_from_take.push_back(r.value_or(-1));
    if (!r) {
      unknown.push_back(take_cameras[t]);
    } else {
      MOCAP_CHECK(mapping.take_from_rig[*r] < 0, "take lists camera '" << take_cameras[t] << "' twice");
      mapping.take_from_rig[*r] = t;
    }
  }
  std::vector<std::string> absent;
  for (int r = 0; r < rig.NumCameras(); ++r) {
    if (mapping.take_from_rig[r] < 0) absent.push_back(rig.cameras[r].name);
  }
  std::string message;
  if (!unknown.empty()) message = "unknown cameras (not in the rig): " + List(unknown);
  if (missing == MissingRigCameras::kError && !absent.empty()) {
    message += (message.empty() ? "" : "; ") +
               std::string("missing cameras (in the rig, not in the take): ") + List(absent);
  }
  if (!message.empty()) throw Error(take_name, "", message);
  return mapping;
}

}  // namespace mocap
