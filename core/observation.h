// core/observation.h — 2-D marker observations (blob centroids) of a take, as in obs.csv + take.json.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap {

// One blob seen by one camera in one frame.
struct Observation2d {
  int frame = 0;                   // From 0.
  int camera = 0;                  // Index into Take::cameras (and the rig's camera of that name).
  Eigen::Vector2d pixel_px{0, 0};  // Raw (distorted) image coordinates, pixel centres on integers.
  std::string label;               // Empty for an unlabelled blob.
  double weight = 1;               // Confidence in [0, 1]; 1 when the file has none.
};

// A recording: the frame rate, the frame count, the cameras by name, and every observation, sorted by
// (frame, camera) as the readers return them.
struct Take {
  double frame_rate_hz = 0;
  int num_frames = 0;
  std::vector<std::string> cameras;
  std::vector<Observation2d> observations;

  double TimeS(int frame) const { return frame / frame_rate_hz; }
  void SortObservations();  // Stable sort by (frame, camera).
  // Throws std::invalid_argument when a frame or camera index is out of range or a number is not finite.
  void Check() const;
};

}  // namespace mocap
