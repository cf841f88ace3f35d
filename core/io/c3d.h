// core/io/c3d.h — C3D files (biomechanics' standard for 3-D points and analog data), read and write, after
// c3d.org's "C3D file format" user guide.
//
// Layout: a file is a sequence of 512-byte blocks. Block 1 is the header (256 16-bit words); its first byte
// is the block number of the parameter section, its second byte 0x50. The parameter section starts with 4
// bytes (byte 3: number of parameter blocks, byte 4: processor type 84 Intel, 85 DEC, 86 SGI/MIPS), then
// group and parameter records (c3d_parameters.h). The data section starts at block POINT:DATA_START; per
// frame it holds POINT:USED points of 4 values (x, y, z, packed residual word) and then the analog samples of
// that frame, all int16 or all float (float when POINT:SCALE < 0). Processors: Intel = little-endian IEEE;
// DEC = little-endian integers and VAX F floats (16-bit words swapped, exponent bias 2 higher); SGI/MIPS =
// big-endian IEEE.
//
// Reading (ReadC3d):
// - The processor comes from the parameter section; the header is decoded with it. The reader follows the
// header's
//   parameter pointer and POINT:DATA_START (header word 9 only when the parameter is absent), never fixed
//   offsets.
// - Counts: POINT:USED points (header word 2 if absent), frames from POINT:FRAMES (unsigned;
// TRIAL:ACTUAL_START/
//   END_FIELD when they give more, for files of over 65535 frames; header words 4-5 if absent). The analog
//   values per frame come from header word 3 (channels x samples per frame), not word 10; channels =
//   ANALOG:USED.
// - Where header and parameters disagree, the parameters win and a warning says so. A file that holds fewer
// frames
//   than it claims is read up to its last complete frame, with a warning; nothing past the end is read and
//   nothing is allocated beyond what the file's size can hold.
// - Points: coordinates x POINT:SCALE rounded to float (integer files; the value a float file of the same
// data
//   holds, so integer and float versions of a recording decode alike) or as stored (float files), in
//   POINT:UNITS (mm, cm or m; anything else is taken as mm with a warning), converted to metres. The fourth
//   word (an int16, or in float files a float holding the same integer) is negative for a missing sample;
//   otherwise its low byte x |POINT:SCALE| is the residual and bits 8-14 the camera mask (bit i: camera i+1
//   saw the point). A residual of exactly 0 means, by the C3D convention, a processed (interpolated,
//   filled) point rather than a measurement: such a sample reads with `filled` set (its residual_m 0, as
//   stored). Axes are kept as stored (C3D is usually Z up; convert explicitly).
// - Analog: value = (raw - ANALOG:OFFSET[c]) x ANALOG:GEN_SCALE x ANALOG:SCALE[c]; raw is unsigned when
// ANALOG:FORMAT
//   is "UNSIGNED". Values are in ANALOG:UNITS (kept as text, not converted).
// - Errors: mocap::Error "FILE:byte B: ..." for an empty or short file, a bad key or processor, a parameter
// pointer or
//   record outside the file, a record running past its section, a data section beyond the file.
//
// Writing (WriteC3d): a header, the parameter tree of the C3dFile with the parameters that describe the data
// replaced when their meaning changed (POINT:USED, FRAMES, SCALE, RATE, DATA_START, LABELS, DESCRIPTIONS,
// UNITS; ANALOG:USED, RATE, LABELS, SCALE, OFFSET, GEN_SCALE, UNITS; TRIAL:ACTUAL_START_FIELD/END_FIELD),
// then the data. Every other parameter is written back unchanged, so a file read and written keeps every
// parameter.
//
// This header is the public entry; the code is in c3d_codec.{h,cc} (number coding, shared helpers),
// c3d_reader.cc and c3d_writer.cc.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/io/c3d_parameters.h"
#include "core/marker_trajectories.h"

namespace mocap {

// Bits of the camera mask in a point's fourth word: cameras 0-6 (MarkerSample::cameras).
inline constexpr int kC3dCameraMaskBits = 7;

enum class C3dProcessor { kIntel = 84, kDec = 85, kMips = 86 };
const char* C3dProcessorName(C3dProcessor processor);  // "Intel", "DEC", "SGI/MIPS".

struct C3dAnalog {
  std::vector<std::string> names;  // ANALOG:LABELS, one per channel.
  std::vector<std::string> units;  // ANALOG:UNITS, one per channel (may be empty strings).
  double rate_hz = 0;
  int samples_per_frame = 0;  // Analog samples per point frame.
  // values(sample, channel), scale and offset applied; sample = frame * samples_per_frame + sub-sample.
  Eigen::MatrixXd values;
  // The conversion read from the file (kept for writing integer analog data back identically).
  std::vector<double> scale;   // ANALOG:SCALE per channel.
  std::vector<double> offset;  // ANALOG:OFFSET per channel.
  double general_scale = 1;    // ANALOG:GEN_SCALE.
  int NumChannels() const { return static_cast<int>(names.size()); }
};

struct C3dFile {
  MarkerTrajectories points;       // Metres, file axes; residual_m and cameras from the fourth word.
  std::string point_units = "mm";  // POINT:UNITS as stored.
  int first_frame = 1;             // Header word 4 (1-based frame number of the first frame).
  C3dAnalog analog;
  C3dParameterTree parameters;  // Every group and parameter of the file.
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_storage = true;
  double point_scale = 0;  // POINT:SCALE as stored (negative for float files); 0: unset (writer chooses).
  std::vector<std::string> warnings;  // Disagreements and repairs found while reading.
};

C3dFile ReadC3d(const std::string& path);
// Decodes bytes as if they were the file `source_name`.
C3dFile ParseC3d(const std::string& source_name, const std::string& bytes);

struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool integer = false;  // Integer storage: coordinates rounded to multiples of the scale.
  // Integer storage: POINT:SCALE in point units per count; 0 picks the file's own |point_scale| when the data
  // fit in int16 with it, else the smallest scale that fits (largest |coordinate| / 32000). Float storage:
  // |POINT:SCALE| is the residual unit: the file's |point_scale| if set, else (largest residual / 255, at
  // least 0.01 point units).
  double scale = 0;
  void Check() const;
};

// Residuals are rounded to the residual unit (|scale|) and clamped to 1-255 units (0 is reserved for filled
// samples); a filled sample is written with residual 0 and no cameras, a measured one without a residual
// with 0 as well (C3D cannot say "measured, residual unknown"); of the cameras of a sample, the 7-bit mask
// keeps cameras 0-6 (kC3dCameraMaskBits).
void WriteC3d(const std::string& path, const C3dFile& file, const C3dWriteOptions& options = {});  // Atomic.
std::string FormatC3d(const C3dFile& file, const C3dWriteOptions& options = {});

// A C3dFile that holds marker trajectories (no analog data), for writers: units "mm", float storage,
// POINT:LABELS from the marker names, POINT:RATE from the trajectories.
C3dFile C3dFromMarkers(const MarkerTrajectories& markers);

}  // namespace mocap
