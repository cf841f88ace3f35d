// core/image.h — an 8-bit grayscale image buffer, row-major, the top-left pixel's centre at (0, 0). A plain
// container so that stages can exchange images without OpenCV in their public headers; convert at the
// boundary (cv::Mat(height, width, CV_8UC1, pixels.data())).
#pragma once

#include <cstdint>
#include <vector>

namespace mocap {

struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height values, row after row.

  Image8() = default;
  Image8(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
  std::uint8_t& At(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  std::uint8_t At(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

}  // namespace mocap
