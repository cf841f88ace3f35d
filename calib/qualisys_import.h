// calib/qualisys_import.h — reads a Qualisys QTM calibration export (`.qca.txt`, XML) into a rig.
//
// The file: <calibration><cameras><camera serial=".." viewrotation="0"> (viewrotation optional, only 0 is
// supported) with, per camera,
//   <fov_video left top right bottom>  the image window in sensor pixels (inclusive bounds);
//   <transform x y z r11 .. r33>        camera position in the world (mm) and the 3x3 matrix M (row-major
//                                       r11 r12 r13 / r21 ..), QTM's camera axes in world coordinates;
//   <intrinsic focalLengthU focalLengthV centerPointU centerPointV radialDistortion1..3
//              tangentalDistortion1..2> focal lengths and principal point in sub-pixels (64 per pixel).
// Conversion (Pose2Sim's read_qca / calib_qca_fun, re-derived and checked against its Calib_qualisys.toml to
// 1e-6 in tests/calib/qualisys_import_test.cc):
//   R (cam_from_world) = diag(1, -1, -1) M     QTM's camera looks along -z with y up; ours along +z, y down;
//   t = -R position_mm / 1000                  metres;
//   fx = focalLengthU / 64, fy = focalLengthV / 64,
//   cx = centerPointU / 64 - fov_video.left, cy = centerPointV / 64 - fov_video.top;
//   image size = (right - left + 1, bottom - top + 1) of <fov_video>; the camera name is `serial`.
// Pixel centres: QTM's sub-pixel coordinates run from sensorMin = 0 to sensorMax = (sensor pixels - 1) * 64
// (69568 = 1087 * 64 for a 1088-pixel-wide sensor), so pixel centres sit on multiples of 64: integers in
// pixels, OpenCV's convention and ours. No half-pixel shift is made.
//
// Distortion: QTM writes radialDistortion1..3 and tangentalDistortion1..2; their model is not published
// with the file. By default (kAsWritten) they become k1, k2, k3, p1, p2 of the OpenCV model unchanged: the
// values (k1 ~ -0.05, k2 ~ 0.14 for a 9 mm lens) have the size of Brown-Conrady coefficients on normalised
// coordinates. Pose2Sim divides them by 64 (kDividedBy64, to reproduce its TOML); that is no unit change of
// a radial polynomial (a coefficient of r^2n would scale by s^2n) and is questioned in pose2sim issue #31.
// kNone drops them. No choice is validated against images; treat QTM distortion as unvalidated.
//
// World: QTM's own world, usually Z up; options.up_axis = kZ turns it to our Y up
// (calib/calibration_up_axis.h).
//
// Errors: bad content (malformed or truncated XML, a missing element or attribute, a number that does not
// parse or is not finite, M not a rotation, a non-positive focal length or image size, a non-zero
// viewrotation, no cameras, a repeated serial) is a mocap::Error naming the file, the line and the element
// and attribute.
#pragma once

#include <string>

#include "calib/calibration_up_axis.h"
#include "core/camera_rig.h"

namespace mocap {

enum class QualisysDistortion { kAsWritten, kDividedBy64, kNone };

struct QualisysImportOptions {
  UpAxis up_axis = UpAxis::kY;  // The file world's up axis; kZ converts it to Y up.
  QualisysDistortion distortion = QualisysDistortion::kAsWritten;
};

CameraRig ReadQualisysCalibration(const std::string& path, const QualisysImportOptions& options = {});
// The same from the file's text; source_name names it in errors.
CameraRig QualisysCalibrationFromXml(const std::string& xml, const std::string& source_name,
                                     const QualisysImportOptions& options = {});

}  // namespace mocap
