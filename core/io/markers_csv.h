// core/io/markers_csv.h — markers.csv: header frame,marker,x_m,y_m,z_m[,residual_m][,cameras][,filled]; one
// row per present sample, a missing marker has no row. Metres. `residual_m` blank = unknown. `cameras`: the
// cameras that contributed, as 0-based indices into the rig's cameras separated by ';' (e.g. "0;3;17"), any
// number of them; blank = unknown, "none" = known to be none (e.g. a gap-filled sample). `filled`: 1 for a
// gap-filled sample (MarkerSample::filled), 0 or blank for a measured one. The writer adds each optional
// column only when some sample has it. The file does not store the frame rate or the frame count:
// the reader takes them (num_frames = -1: one past the largest frame in the file; then frames x markers may
// be at most 64 x the rows or 2^20, whichever is larger, else an error: a corrupt frame number allocates
// nothing).
#pragma once

#include <string>

#include "core/marker_trajectories.h"

namespace mocap {

MarkerTrajectories ReadMarkersCsv(const std::string& path, double frame_rate_hz, int num_frames = -1);
// Markers in order of first appearance. Errors name the file and line (bad number, negative frame, a frame
// beyond num_frames, the same marker twice in a frame).
void WriteMarkersCsv(const std::string& path,
                     const MarkerTrajectories& markers);  // Atomic; exact round trip.

}  // namespace mocap
