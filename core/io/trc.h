// core/io/trc.h — TRC marker files in OpenSim's dialect, read and write.
//
// Layout (tab separated):
//   PathFileType  4  (X/Y/Z)  NAME
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//   60.00     60.00       151        41          mm     60.00         1                   151
//   Frame#  Time  M1 <tab><tab> M2 <tab><tab> ...
//                 X1  Y1  Z1  X2  Y2  Z2 ...
//   (optional blank line)
//   1  0.000  x y z  x y z ...                       one row per frame; a blank field is a missing coordinate
//
// Reading: the header keys are found by name (any order; DataRate, NumFrames, NumMarkers and Units required).
// Rows are placed by frame number, not by Time (files round the Time column): frame index = Frame# - the
// first row's Frame#. A marker with any blank (or NaN) coordinate in a row is missing in that frame; rows may
// end early (the rest missing). Units mm, cm, dm, m, in, ft become metres. Axes are kept as stored (OpenSim
// is Y up). Frames are those of the rows, markers those named on line 4: a NumFrames or NumMarkers that
// disagrees gives a warning and allocates nothing. Errors: mocap::Error "FILE:line N: ..." for a missing
// header key, a bad number or frame number, a frame twice, a row with more values than markers, unknown
// units, frame numbers so sparse that the file could not hold the frames.
#pragma once

#include <string>
#include <vector>

#include "core/marker_trajectories.h"

namespace mocap {

struct TrcFile {
  MarkerTrajectories markers;  // Metres; frame rate = DataRate.
  std::string units;           // As stored ("mm", ...).
  int first_frame_number = 1;  // Frame# of the first row.
  double camera_rate_hz = 0;
  std::vector<std::string> warnings;
};

TrcFile ReadTrc(const std::string& path);
TrcFile ParseTrc(const std::string& source_name, const std::string& text);

struct TrcWriteOptions {
  std::string units = "mm";  // mm, cm, dm, m, in or ft.
};

// Writes OpenSim's layout with frame numbers from 1 and Time = frame / rate; coordinates printed with the
// shortest text that reads back to the same double (a round trip is exact up to the unit conversion, ~1e-16
// relative). Missing markers are blank fields. Marker names must not contain tabs or line breaks (checked).
void WriteTrc(const std::string& path, const MarkerTrajectories& markers,
              const TrcWriteOptions& options = {});
std::string FormatTrc(const std::string& file_name, const MarkerTrajectories& markers,
                      const TrcWriteOptions& options = {});

}  // namespace mocap
