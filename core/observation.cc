#include "core/observation.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mocap {

void Take::SortObservations() {
  std::stable_sort(observations.begin(), observations.end(),
                   [](const Observation2d& a, const Observation2d& b) {
                     return a.frame != b.frame ? a.frame < b.frame : a.camera < b.camera;
                   });
}

void Take::Check() const {
  MOCAP_CHECK(std::isfinite(frame_rate_hz) && frame_rate_hz > 0, "take: frame rate must be positive");
  MOCAP_CHECK(num_frames >= 0, "take: negative frame count");
  for (const Observation2d& o : observations) {
    MOCAP_CHECK(o.frame >= 0 && o.frame < num_frames,
                "take: observation frame " << o.frame << " out of range");
    MOCAP_CHECK(o.camera >= 0 && o.camera < static_cast<int>(cameras.size()),
                "take: observation camera index " << o.camera << " out of range");
    MOCAP_CHECK(o.pixel_px.allFinite() && std::isfinite(o.weight), "take: non-finite observation");
  }
}

}  // namespace mocap
