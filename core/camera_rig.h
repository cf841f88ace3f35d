// core/camera_rig.h — a set of named, synchronised cameras sharing one world frame (guide: Y up, metres).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"

namespace mocap {

struct CameraRig {
  std::vector<Camera> cameras;

  int NumCameras() const { return static_cast<int>(cameras.size()); }
  // Index of the camera with this name, std::nullopt when there is none.
  std::optional<int> IndexOf(const std::string& name) const;
  std::vector<std::string> Names() const;
  // Checks every camera and that names are unique and non-empty; throws std::invalid_argument.
  void Check() const;
};

}  // namespace mocap
