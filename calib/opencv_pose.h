// calib/opencv_pose.h — OpenCV's pose of a solvePnP or calibrateCamera result (a Rodrigues rotation vector and
// a translation, target_from_source) as a Rigid3d.
#pragma once

#include <opencv2/core.hpp>

#include "core/rigid3.h"

namespace mocap {

// rvec and tvec: 3 x 1 (or 1 x 3) CV_64F.
Rigid3d RigidFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec);

}  // namespace mocap
