// reconstruct/grey_image.h — an 8- or 16-bit grayscale image for blob detection, row-major, the top-left
// pixel's centre at (0, 0) (core/image.h's conventions, with 16-bit values as machine-vision cameras give).
// A plain container: no OpenCV type in the public header; the .cc converts at the boundary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace mocap {

struct GreyImage {
  int width_px = 0;
  int height_px = 0;
  int bit_depth = 8;                  // 8 or 16: values lie in [0, 2^bit_depth - 1].
  std::vector<std::uint16_t> values;  // width_px * height_px values, row after row.

  GreyImage() = default;
  GreyImage(int width, int height, int depth = 8, std::uint16_t fill = 0)
      : width_px(width),
        height_px(height),
        bit_depth(depth),
        values(static_cast<std::size_t>(width) * height, fill) {}

  int MaxValue() const { return (1 << bit_depth) - 1; }
  std::uint16_t& At(int x, int y) { return values[static_cast<std::size_t>(y) * width_px + x]; }
  std::uint16_t At(int x, int y) const { return values[static_cast<std::size_t>(y) * width_px + x]; }
  // Throws std::invalid_argument when the size is not positive, the bit depth is neither 8 nor 16, the
  // buffer has the wrong length or a value exceeds MaxValue().
  void Check() const;
};

GreyImage GreyImageFromImage8(const Image8& image);

// Reads an 8- or 16-bit PNG (a colour PNG is converted to grey). Throws mocap::Error naming the path when
// the file is missing or cannot be decoded.
GreyImage ReadGreyImagePng(const std::string& path);

}  // namespace mocap
