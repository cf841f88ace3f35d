// ik/measured_scaling.h — segment scale factors as OpenSim's Scale tool computes them from a Scale setup
// (ModelScaler, core/io/osim.h), for a subject calibration that holds them (ik/subject_calibration.h).
//
// A measurement's factor is the mean over its marker pairs (a, b) of  d_static(a, b) / d_model(a, b):
//   d_static: the distance between the two markers' mean positions over the static trial's frames whose time
//             (frame index / frame rate) lies in the setup's time range (OpenSim averages the frames first);
//   d_model:  the distance between the model's two markers in its neutral pose (coordinates at their
//             defaults: the unscaled model in OpenSim's default state).
// The steps run in the setup's scaling order: "measurements" gives every body of each measurement its factor,
// "manualScale" gives the listed bodies theirs; a later step sets a body again. Bodies that no step sets keep
// 1, as OpenSim leaves them unscaled. Bodies are the model's joints (one per OpenSim body, core/io/osim.h).
//
// A body the model lacks is skipped and listed (OpenSim's gait2354 setup scales patellae the model does not
// have). Errors (mocap::Error): a measurement naming a marker the model lacks (naming the setup and the
// measurement), a marker that the static trial lacks or never shows in the time range, a time range with no
// frame (naming the static trial).
#pragma once

#include <string>
#include <vector>

#include "core/io/osim.h"
#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"

namespace mocap {

struct MeasuredScaleFactor {
  std::string measurement;
  double factor = 1;                     // The mean ratio over its pairs.
  std::vector<double> model_distance_m;  // Per marker pair.
  std::vector<double> static_distance_m;
};

struct MeasuredScaling {
  std::vector<double> segment_scale;  // Per joint of the model.
  // Per joint: "measurement NAME", "manual" or "unscaled": which step set it last.
  std::vector<std::string> source;
  std::vector<MeasuredScaleFactor> measurements;  // Those of the setup's MeasurementSet, in its order.
  int num_static_frames = 0;                      // In the time range.
  std::vector<std::string> skipped_bodies;        // Named by the setup, not in the model.
};

MeasuredScaling ScaleFromSetup(const KinematicModel& generic, const MarkerTrajectories& static_trial,
                               const OsimScaleSetup& setup, const std::string& setup_name,
                               const std::string& static_name);

}  // namespace mocap
