#include "core/camera_rig.h"

#include <set>

#include "core/error.h"

namespace mocap {

std::optional<int> CameraRig::IndexOf(const std::string& name) const {
  for (int i = 0; i < NumCameras(); ++i) {
    if (cameras[i].name == name) return i;
  }
  return std::nullopt;
}

std::vector<std::string> CameraRig::Names() const {
  std::vector<std::string> names;
  for (const Camera& camera : cameras) names.push_back(camera.name);
  return names;
}

void CameraRig::Check() const {
  std::set<std::string> seen;
  for (const Camera& camera : cameras) {
    MOCAP_CHECK(!camera.name.empty(), "rig: a camera has an empty name");
    MOCAP_CHECK(seen.insert(camera.name).second, "rig: camera name '" << camera.name << "' is used twice");
    camera.Check();
  }
}

}  // namespace mocap
