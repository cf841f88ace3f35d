// sim/marker_set.h — markers and capsules for a skeleton read from a motion file (BVH, ASF/AMC).
#pragma once

#include <string>

#include "core/kinematic_model.h"

namespace mocap::sim {

// The skeleton with the markers and capsules of a marker-set file
//   {"format": "mocap-markerset/1", "markers": [{"name", "segment", "offset_m", "diameter_m"}],
//    "capsules": [{"segment", "from_m", "to_m", "radius_m"}]}
// (segments name the file's joints; offsets in metres, in the segment frames of the file's world-aligned rest
// pose). Without capsules, each segment gets one along its bone: from the joint to its farthest child, radius
// 12% of that length within [0.02, 0.07] m. Errors name the marker-set file and entry.
KinematicModel ApplyMarkerSet(const KinematicModel& skeleton, const std::string& markerset_path);

}  // namespace mocap::sim
