// core/io/take_io.h — a take folder: obs.csv beside take.json (guide, section 4).
//
// obs.csv: header frame,camera,x_px,y_px,label,weight[,diameter_px]; one row per blob; `camera` a name listed
// in take.json; pixels raw (distorted); `label` empty when unlabelled; `weight` (confidence, >= 0) blank or
// absent = 1; `diameter_px` (blob diameter, > 0) blank or absent = unknown. Rows may come in any order.
// take.json: {"format": "mocap-take/1", "frame_rate_hz", "num_frames", "cameras": [names], "image_size_px":
// {"cam01": [w, h], ...}}; image_size_px is optional and may list some cameras only.
//
// Exactness: pixels are doubles written in the shortest text that reads back to the same double; weight
// and diameter are floats (core/observation.h) written in the shortest text that reads back to the same
// float. A file written by WriteTake reads back identical.
#pragma once

#include <string>

#include "core/observation.h"

namespace mocap {

// Reads DIR/take.json and DIR/obs.csv. Errors name the file and the line or JSON path: an unknown camera, a
// frame outside [0, num_frames), a non-finite pixel, a negative weight, a non-positive diameter, an image
// size for a camera the take does not list.
Take ReadTake(const std::string& dir);
// Parses obs.csv against the take's cameras and frame count (take.json already read); fills
// take->observations and take->labels, sorted by camera within each frame.
void ReadObservationsCsv(const std::string& path, Take* take);
// Writes DIR/take.json and DIR/obs.csv atomically, observations in their stored order; the diameter_px
// column only when some observation has a diameter, image_size_px only when some size is known.
void WriteTake(const std::string& dir, const Take& take);

}  // namespace mocap
