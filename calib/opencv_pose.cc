// calib/opencv_pose.cc — rotation vector and translation to Rigid3d (see the header).
#include "calib/opencv_pose.h"

#include <opencv2/calib3d.hpp>

namespace mocap {

Rigid3d RigidFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int i = 0; i < 3; ++i) {
    translation[i] = tvec.at<double>(i);
    for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
  }
  return Rigid3d::FromMatrix(rotation, translation);
}

}  // namespace mocap
