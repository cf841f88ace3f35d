// core/io/take_io.h — a take folder: obs.csv (header frame,camera,x_px,y_px,label,weight; camera by name;
// pixels raw; label empty when unlabelled; weight optional, default 1) beside take.json ({"format":
// "mocap-take/1", "frame_rate_hz", "num_frames", "cameras": [names]}).
#pragma once

#include <string>

#include "core/observation.h"

namespace mocap {

// Reads DIR/take.json and DIR/obs.csv. Errors name the file and line: an unknown camera, a frame outside
// [0, num_frames), a non-finite pixel or weight.
Take ReadTake(const std::string& dir);
// Parses obs.csv text against the take's camera list (take.json already read).
void ReadObservationsCsv(const std::string& path, Take* take);
// Writes DIR/take.json and DIR/obs.csv atomically, observations in their stored order, numbers in the
// shortest text that reads back exactly.
void WriteTake(const std::string& dir, const Take& take);

}  // namespace mocap
