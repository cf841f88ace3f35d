// apps/compare_input.h — what `mocap compare` compares, read from any file the project reads:
//   - a skeleton motion: BVH, ASF/AMC (core/io/motion_file.h);
//   - the pipeline's joint angles: angles.csv with root.csv beside it (core/io/motion_csv.h) on a model given
//     with --model, else the "model" of the ik report.json beside them; the frame rate from --rate, else that
//     report's frame_rate_hz;
//   - labelled markers: C3D, TRC, markers.csv (apps/marker_file.h) as point features for d^p
//     (similarity/pose_features.h, MarkerPoseFeatures: gaps interpolated, markers never seen left out).
#pragma once

#include <optional>
#include <string>

#include "core/io/motion_file.h"
#include "similarity/pose_features.h"

namespace mocap::apps {

struct CompareInputOptions {
  std::string skeleton;  // ASF of an AMC (default: the .asf beside it).
  std::string model;     // Model of an angles.csv.
  double rate_hz = 0;    // Frame rate of an angles.csv or a markers.csv.
};

struct CompareInput {
  enum class Kind { kMotion, kJointAngles, kMarkers };
  Kind kind = Kind::kMotion;
  PoseFeatures features;
  std::optional<MotionFile> motion;  // Motions and joint angles (for --warp); none for markers.
  MarkerFeatureReport markers;       // Markers: what was interpolated or left out.
  bool HasRotations() const { return kind != Kind::kMarkers; }
};
const char* CompareInputKindName(CompareInput::Kind kind);  // "motion", "joint angles", "markers".

// Throws mocap::Error naming the file (an empty take, a file it cannot read, a missing model or rate) or
// UsageError for an extension it does not know.
CompareInput ReadCompareInput(const std::string& path, const CompareInputOptions& options);

// UsageError unless `cost` (the --cost value) applies to the input: marker takes have no joint rotations, so
// only "points" (d^p) does.
void CheckCostApplies(const CompareInput& input, const std::string& cost);

// Two marker inputs restricted to the markers they share, by name, in A's order. Throws mocap::Error naming
// b_path when they share none.
void KeepSharedMarkers(CompareInput& a, CompareInput& b, const std::string& b_path);

}  // namespace mocap::apps
