#include "calib/opencv_yaml_export.h"

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/io/file_util.h"
#include "core/rotation_vector.h"

namespace mocap {

std::string OpenCvYamlText(const CameraRig& rig, const OpenCvYamlExportOptions& options) {
  rig.Check();
  const CameraRig file_rig = RigInFileWorld(rig, options.up_axis);
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "format"
     << "mocap-rig/1";
  fs << "units"
     << "m";
  fs << "up_axis" << UpAxisName(options.up_axis);
  fs << "pixel_centres"
     << "integers";
  fs << "cameras"
     << "[";
  for (const Camera& c : file_rig.cameras) {
    const Distortion d = c.distortion();
    const cv::Matx33d k(c.fx_px(), 0, c.cx_px(), 0, c.fy_px(), c.cy_px(), 0, 0, 1);
    cv::Mat r, rvec, t;
    cv::eigen2cv(Eigen::Matrix3d(c.cam_from_world.RotationMatrix()), r);
    cv::eigen2cv(Eigen::Vector3d(RotationVectorFromQuaternion(c.cam_from_world.rotation)), rvec);
    cv::eigen2cv(c.cam_from_world.translation, t);
    fs << "{";
    fs << "name" << c.name;
    fs << "image_width" << c.width_px << "image_height" << c.height_px;
    fs << "camera_matrix" << cv::Mat(k);
    fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(d.k1, d.k2, d.p1, d.p2, d.k3));
    fs << "rotation_matrix" << r << "rotation_vector" << rvec << "translation" << t;
    fs << "}";
  }
  fs << "]";
  return fs.releaseAndGetString();
}

void WriteOpenCvYaml(const std::string& path, const CameraRig& rig, const OpenCvYamlExportOptions& options) {
  WriteFileAtomically(path, OpenCvYamlText(rig, options));
}

}  // namespace mocap
