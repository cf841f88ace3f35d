#include "calib/opencv_yaml_export.h"

#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/rotation_vector.h"
#include "sim/rig_generator.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

// cv::FileStorage writes doubles with 17 significant digits, which read back exactly; the rotation vector
// goes through log(q) and the matrix through q -> R, so values agree to a few ulps of numbers below ~2000.
constexpr double kYamlTolerance = 1e-12;

CameraRig ThreeCameraRig() {
  sim::RigOptions options;
  options.num_cameras = 3;
  options.k3 = {-0.01, 0.01};
  return sim::GenerateRig(options, 11);
}

template <typename Derived>
double MaxAbs(const cv::Mat& m, const Eigen::MatrixBase<Derived>& expected) {
  EXPECT_EQ(m.rows, expected.rows());
  EXPECT_EQ(m.cols, expected.cols());
  double max = 0;
  for (int i = 0; i < m.rows && i < expected.rows(); ++i) {
    for (int j = 0; j < m.cols && j < expected.cols(); ++j)
      max = std::max(max, std::abs(m.at<double>(i, j) - expected(i, j)));
  }
  return max;
}

void ExpectReadsBack(const std::string& path, const CameraRig& rig, const char* up_axis) {
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(static_cast<std::string>(fs["format"]), "mocap-rig/1");
  EXPECT_EQ(static_cast<std::string>(fs["units"]), "m");
  EXPECT_EQ(static_cast<std::string>(fs["up_axis"]), up_axis);
  const cv::FileNode cameras = fs["cameras"];
  ASSERT_TRUE(cameras.isSeq());
  ASSERT_EQ(static_cast<int>(cameras.size()), rig.NumCameras());
  for (int i = 0; i < rig.NumCameras(); ++i) {
    const Camera& c = rig.cameras[i];
    const cv::FileNode n = cameras[i];
    EXPECT_EQ(static_cast<std::string>(n["name"]), c.name);
    EXPECT_EQ(static_cast<int>(n["image_width"]), c.width_px);
    EXPECT_EQ(static_cast<int>(n["image_height"]), c.height_px);
    cv::Mat k, d, r, rvec, t;
    n["camera_matrix"] >> k;
    n["distortion_coefficients"] >> d;
    n["rotation_matrix"] >> r;
    n["rotation_vector"] >> rvec;
    n["translation"] >> t;
    Eigen::Matrix3d expected_k;
    expected_k << c.fx_px(), 0, c.cx_px(), 0, c.fy_px(), c.cy_px(), 0, 0, 1;
    const Distortion dist = c.distortion();
    EXPECT_LT(MaxAbs(k, expected_k), kYamlTolerance);
    EXPECT_LT(MaxAbs(d, Eigen::RowVectorXd{{dist.k1, dist.k2, dist.p1, dist.p2, dist.k3}}), kYamlTolerance);
    EXPECT_LT(MaxAbs(r, c.cam_from_world.RotationMatrix()), kYamlTolerance);
    EXPECT_LT(MaxAbs(rvec, RotationVectorFromQuaternion(c.cam_from_world.rotation)), kYamlTolerance);
    EXPECT_LT(MaxAbs(t, c.cam_from_world.translation), kYamlTolerance);
  }
}

TEST(OpenCvYamlExport, FileStorageReadsTheValuesBack) {
  const CameraRig rig = ThreeCameraRig();
  const std::string path = (testing::ScratchDir("opencv_yaml_export") / "rig.yaml").string();
  WriteOpenCvYaml(path, rig);
  ExpectReadsBack(path, rig, "y");
}

TEST(OpenCvYamlExport, ZUpExportTurnsTheWorld) {
  const CameraRig rig = ThreeCameraRig();
  const std::string path = (testing::ScratchDir("opencv_yaml_export_z") / "rig.yaml").string();
  WriteOpenCvYaml(path, rig, {.up_axis = UpAxis::kZ});
  ExpectReadsBack(path, RigInFileWorld(rig, UpAxis::kZ), "z");
  // Our height y is the file's z.
  const Eigen::Vector3d c = rig.cameras[0].CentreInWorld();
  EXPECT_LT(
      (RigInFileWorld(rig, UpAxis::kZ).cameras[0].CentreInWorld() - Eigen::Vector3d(c.x(), -c.z(), c.y()))
          .norm(),
      kYamlTolerance);
}

TEST(OpenCvYamlExport, RefusesAnInvalidRig) {
  CameraRig rig = ThreeCameraRig();
  rig.cameras[1].fx_px() = -1;
  EXPECT_THROW(OpenCvYamlText(rig), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
