// calib/target_observations.h — a calibration target with identified points (chessboard or ChArUco
// corners, a marker frame) and what cameras saw of it, with their CSV files.
//
// Files:
//   observations CSV: header `frame,camera,point_id,x_px,y_px`, one row per point seen; `camera` is a name
//     (the calibrated rig's cameras take these names, in order of first appearance); pixels are raw
//     (distorted) image coordinates, pixel centres on integers (core/camera.h); frame >= 0, point_id >= 0.
//   object CSV: header `point_id,x_m,y_m,z_m`, the target's points in its own frame, metres.
// A frame is one instant: the target is rigid and still across the cameras that saw it in that frame.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap {

// The target's points in its own frame (metres), by point id.
struct CalibrationTarget {
  std::map<int, Eigen::Vector3d> points_in_target;
  bool IsPlanar() const;  // All points on one plane z = 0 of the target frame.
  void Check() const;     // Throws std::invalid_argument: fewer than 4 points or a non-finite coordinate.
};

struct TargetObservation {
  int frame = 0;
  int camera = 0;  // Index into TargetObservations::cameras.
  int point_id = 0;
  Eigen::Vector2d pixel_px{0, 0};
};

struct TargetObservations {
  std::vector<std::string> cameras;  // Names.
  std::vector<TargetObservation> observations;
  // Throws std::invalid_argument: a bad camera index, a negative frame or id, a non-finite pixel, or one
  // point seen twice by a camera in a frame.
  void Check() const;
};

// Readers: mocap::Error with the file and line on a bad row, a missing column or a duplicate point.
TargetObservations ReadTargetObservationsCsv(const std::string& path);
CalibrationTarget ReadCalibrationTargetCsv(const std::string& path);
// Writers (atomic), the readers' formats.
void WriteTargetObservationsCsv(const std::string& path, const TargetObservations& observations);

}  // namespace mocap
