#include "reconstruct/grey_image.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace mocap {

void GreyImage::Check() const {
  MOCAP_CHECK(width_px > 0 && height_px > 0,
              "image size must be positive, got " << width_px << " x " << height_px);
  MOCAP_CHECK(bit_depth == 8 || bit_depth == 16, "bit depth must be 8 or 16, got " << bit_depth);
  MOCAP_CHECK(values.size() == static_cast<std::size_t>(width_px) * height_px,
              "image of " << width_px << " x " << height_px << " holds " << values.size() << " values");
  if (bit_depth == 8) {
    MOCAP_CHECK(std::all_of(values.begin(), values.end(), [](std::uint16_t v) { return v <= 255; }),
                "an 8-bit image holds a value above 255");
  }
}

GreyImage GreyImageFromImage8(const Image8& image) {
  GreyImage grey(image.width, image.height, 8);
  std::copy(image.pixels.begin(), image.pixels.end(), grey.values.begin());
  return grey;
}

GreyImage ReadGreyImagePng(const std::string& path) {
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path, "", std::string("cannot decode the image: ") + e.what());
  }
  if (mat.empty()) throw Error(path, "", "cannot read the image (missing, unreadable or not an image)");
  if (mat.channels() == 3) cv::cvtColor(mat, mat, cv::COLOR_BGR2GRAY);
  if (mat.channels() == 4) cv::cvtColor(mat, mat, cv::COLOR_BGRA2GRAY);
  if (mat.channels() != 1 || (mat.depth() != CV_8U && mat.depth() != CV_16U)) {
    throw Error(path, "", "expected an 8- or 16-bit grey image");
  }
  GreyImage grey(mat.cols, mat.rows, mat.depth() == CV_8U ? 8 : 16);
  for (int y = 0; y < mat.rows; ++y) {
    for (int x = 0; x < mat.cols; ++x) {
      grey.At(x, y) = mat.depth() == CV_8U ? mat.at<std::uint8_t>(y, x) : mat.at<std::uint16_t>(y, x);
    }
  }
  return grey;
}

}  // namespace mocap
