#include "reconstruct/blob_detection.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace mocap {

namespace {

// Median and MAD-based sigma of an image's values (a histogram: values are at most 16-bit).
void BackgroundStatistics(const GreyImage& image, double* background, double* noise) {
  std::vector<std::int64_t> histogram(static_cast<std::size_t>(image.MaxValue()) + 1, 0);
  for (std::uint16_t v : image.values) ++histogram[v];
  const std::int64_t half = (static_cast<std::int64_t>(image.values.size()) + 1) / 2;
  auto quantile_value = [&](const std::vector<std::int64_t>& h) {
    std::int64_t seen = 0;
    for (std::size_t v = 0; v < h.size(); ++v) {
      seen += h[v];
      if (seen >= half) return static_cast<int>(v);
    }
    return static_cast<int>(h.size()) - 1;
  };
  const int median = quantile_value(histogram);
  std::vector<std::int64_t> deviations(histogram.size(), 0);
  for (std::size_t v = 0; v < histogram.size(); ++v)
    deviations[std::abs(static_cast<int>(v) - median)] += histogram[v];
  *background = median;
  *noise = 1.4826 * quantile_value(deviations);
}

struct Component {
  int label;
  DetectedBlob blob;
  double area_at_peak_sum = 0;  // sum(I - background) over the window.
};

}  // namespace

void BlobDetectionOptions::Check() const {
  MOCAP_CHECK(!threshold || std::isfinite(*threshold), "threshold must be finite");
  MOCAP_CHECK(threshold_sigmas > 0, "threshold_sigmas must be positive, got " << threshold_sigmas);
  MOCAP_CHECK(min_contrast >= 0 && min_contrast < 1, "min_contrast must be in [0, 1), got " << min_contrast);
  MOCAP_CHECK(min_area_px >= 1 && min_area_px <= max_area_px,
              "need 1 <= min_area_px <= max_area_px, got " << min_area_px << " and " << max_area_px);
  MOCAP_CHECK(min_axis_ratio >= 0 && min_axis_ratio <= 1, "min_axis_ratio must be in [0, 1]");
  MOCAP_CHECK(merged_axis_ratio >= 0 && merged_axis_ratio <= 1, "merged_axis_ratio must be in [0, 1]");
  MOCAP_CHECK(merged_area_ratio == 0 || merged_area_ratio > 1, "merged_area_ratio must be 0 (off) or > 1");
  MOCAP_CHECK(centroid_margin_px >= 0 && centroid_margin_px <= 16, "centroid_margin_px must be in [0, 16]");
}

BlobDetectionCounts& BlobDetectionCounts::operator+=(const BlobDetectionCounts& other) {
  found += other.found;
  merged += other.merged;
  partly_hidden += other.partly_hidden;
  rejected_size += other.rejected_size;
  rejected_shape += other.rejected_shape;
  return *this;
}

std::vector<DetectedBlob> DetectBlobs(const GreyImage& image, const BlobDetectionOptions& options,
                                      const GreyImage* mask, BlobDetectionCounts* counts) {
  options.Check();
  image.Check();
  if (mask) {
    MOCAP_CHECK(mask->width_px == image.width_px && mask->height_px == image.height_px,
                "mask of " << mask->width_px << " x " << mask->height_px << " for an image of "
                           << image.width_px << " x " << image.height_px);
  }
  const int w = image.width_px, h = image.height_px;
  auto masked = [&](int x, int y) { return mask && mask->At(x, y) != 0; };

  BlobDetectionCounts c;
  BackgroundStatistics(image, &c.background, &c.noise);
  c.threshold = options.threshold ? *options.threshold
                                  : c.background + std::max(options.threshold_sigmas * c.noise,
                                                            options.min_contrast * image.MaxValue());
  cv::Mat binary(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) binary.at<std::uint8_t>(y, x) = image.At(x, y) > c.threshold && !masked(x, y);
  }
  cv::Mat labels, stats, centroids;
  const int num_labels = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);

  std::vector<Component> components;
  for (int label = 1; label < num_labels; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area_px || area > options.max_area_px) {
      ++c.rejected_size;
      continue;
    }
    const int bx = stats.at<int>(label, cv::CC_STAT_LEFT), by = stats.at<int>(label, cv::CC_STAT_TOP);
    const int bw = stats.at<int>(label, cv::CC_STAT_WIDTH), bh = stats.at<int>(label, cv::CC_STAT_HEIGHT);
    Component comp{label, {}};
    DetectedBlob& b = comp.blob;
    b.area_px = area;
    b.partly_hidden = bx == 0 || by == 0 || bx + bw == w || by + bh == h;
    // Shape from the component's own pixels (positive weights): an isotropic cut keeps a disc isotropic.
    double s = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int y = by; y < by + bh; ++y) {
      for (int x = bx; x < bx + bw; ++x) {
        if (labels.at<int>(y, x) != label) continue;
        const double v = image.At(x, y) - c.background;
        b.peak = std::max(b.peak, static_cast<double>(image.At(x, y)));
        s += v, sx += v * x, sy += v * y, sxx += v * x * x, syy += v * y * y, sxy += v * x * y;
      }
    }
    const double mx = sx / s, my = sy / s;
    const double cxx = sxx / s - mx * mx, cyy = syy / s - my * my, cxy = sxy / s - mx * my;
    const double mean = 0.5 * (cxx + cyy), spread = std::hypot(0.5 * (cxx - cyy), cxy);
    const double major = mean + spread, minor = std::max(0.0, mean - spread);
    b.axis_ratio = major > 0 ? std::sqrt(minor / major) : 1;
    if (b.axis_ratio < options.min_axis_ratio) {
      ++c.rejected_shape;
      continue;
    }
    // Centre and size over the grown window, signed weights (see the header, step 4).
    const int m = options.centroid_margin_px;
    double ws = 0, wx = 0, wy = 0;
    for (int y = std::max(0, by - m); y < std::min(h, by + bh + m); ++y) {
      for (int x = std::max(0, bx - m); x < std::min(w, bx + bw + m); ++x) {
        const int l = labels.at<int>(y, x);
        if (l != label && l != 0) continue;
        if (masked(x, y)) {
          b.partly_hidden = true;
          continue;
        }
        const double v = image.At(x, y) - c.background;
        ws += v, wx += v * x, wy += v * y;
      }
    }
    // A window whose signed sum is not clearly positive (a faint component in noise): use the cut's centre.
    b.centre_px = ws > 0.5 * s ? Eigen::Vector2d(wx / ws, wy / ws) : Eigen::Vector2d(mx, my);
    comp.area_at_peak_sum = std::max({ws, s, 1e-3});
    components.push_back(comp);
  }

  std::vector<DetectedBlob> blobs;
  if (components.empty()) {
    if (counts) *counts = c;
    return blobs;
  }
  std::vector<double> peaks;
  for (const Component& comp : components) peaks.push_back(comp.blob.peak);
  std::nth_element(peaks.begin(), peaks.begin() + peaks.size() / 2, peaks.end());
  const double peak_contrast = std::max(1.0, peaks[peaks.size() / 2] - c.background);
  std::vector<double> areas;
  for (Component& comp : components) {
    const double area = comp.area_at_peak_sum / peak_contrast;
    comp.blob.diameter_px = 2 * std::sqrt(area / std::numbers::pi);
    areas.push_back(area);
  }
  std::vector<double> sorted_areas = areas;
  std::nth_element(sorted_areas.begin(), sorted_areas.begin() + sorted_areas.size() / 2, sorted_areas.end());
  const double median_area = sorted_areas[sorted_areas.size() / 2];
  for (std::size_t i = 0; i < components.size(); ++i) {
    DetectedBlob& b = components[i].blob;
    b.merged = b.axis_ratio < options.merged_axis_ratio ||
               (options.merged_area_ratio > 0 && components.size() >= 3 &&
                areas[i] > options.merged_area_ratio * median_area);
    c.found += 1;
    c.merged += b.merged;
    c.partly_hidden += b.partly_hidden;
    blobs.push_back(b);
  }
  if (counts) *counts = c;
  return blobs;
}

}  // namespace mocap
