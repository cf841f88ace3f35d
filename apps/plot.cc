#include "apps/plot.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <plplot/plplot.h>

#include "core/error.h"
#include "core/io/file_util.h"

namespace mocap::apps {

namespace {

// PLplot's state is global (streams, handlers): one figure at a time in the process.
std::mutex& PlplotMutex() {
  static std::mutex mutex;
  return mutex;
}

// What plexit would otherwise end the process with.
struct PlplotExit : std::runtime_error {
  using std::runtime_error::runtime_error;
};

int ThrowOnPlplotExit(PLCHAR_VECTOR message) { throw PlplotExit(message ? message : "unknown error"); }

// PLplot reads '#' as the start of an escape sequence; "##" is a literal '#'.
std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

constexpr PLINT kBackgroundIndex = 0, kAxesIndex = 1, kLayerIndex = 2, kLegendIndex = 3;
constexpr PLINT kNumColours0 = kLegendIndex + kMaxLegendEntries;
constexpr int kColourMapSteps = 256;
// Of the viewport's height; the bar is centred on it, and its exponent label sits above.
constexpr PLFLT kColourBarLength = 0.85;
// The viewport of a panel with an image, in its subpage (fractions: x from the left, y from the bottom), with
// room on the right for the colour bar.
constexpr PLFLT kImageViewport[4] = {0.11, 0.80, 0.11, 0.91};

void UseColour(const PlotColour& c) {
  plscol0(kLayerIndex, c.r, c.g, c.b);
  plcol0(kLayerIndex);
}

bool HasDevice(const char* name) {
  // plgDevs fills arrays the caller provides; count is their capacity on the way in (one slot for the
  // terminating null), the number of devices on the way out.
  constexpr int kCapacity = 128;
  std::vector<PLCHAR_VECTOR> menu(kCapacity), names(kCapacity);
  PLCHAR_VECTOR* menu_data = menu.data();
  PLCHAR_VECTOR* names_data = names.data();
  int count = kCapacity;
  plgDevs(&menu_data, &names_data, &count);
  for (int i = 0; i < count && i < kCapacity; ++i)
    if (names[i] != nullptr && std::strcmp(names[i], name) == 0) return true;
  return false;
}

// The colour bar's map (cmap1), linear in RGB between the control colours.
void SetColourMap(const PlotImage& image) {
  std::vector<PLFLT> r, g, b, at;
  const std::size_t n = image.colour_map.size();
  for (std::size_t k = 0; k < n; ++k) {
    r.push_back(image.colour_map[k].r / 255.0);
    g.push_back(image.colour_map[k].g / 255.0);
    b.push_back(image.colour_map[k].b / 255.0);
    at.push_back(static_cast<double>(k) / static_cast<double>(n - 1));
  }
  plscmap1n(kColourMapSteps);
  plscmap1l(1, static_cast<PLINT>(n), at.data(), r.data(), g.data(), b.data(), nullptr);
}

PlotColour MapColour(const PlotImage& image, double value) {
  if (std::isnan(value)) return image.missing_colour;
  const double t = std::clamp((value - image.value_min) / (image.value_max - image.value_min), 0.0, 1.0) *
                   static_cast<double>(image.colour_map.size() - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(t), image.colour_map.size() - 2);
  const double u = t - static_cast<double>(k);
  const PlotColour &a = image.colour_map[k], &b = image.colour_map[k + 1];
  auto mix = [u](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + u * (static_cast<double>(y) - x)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// PLplot's plimage draws every cell as a filled polygon through Cairo: some 2 us a cell, seconds for a
// large matrix. The raster is painted into the page before PLplot draws (memcairo starts from the buffer's
// contents), at pixel resolution, into the panel's viewport (kImageViewport of its subpage, which DrawPanel
// sets with plvpor): PLplot then draws the axes, the other layers and the colour bar over it.
void PaintImage(const PlotFigure& figure, std::size_t k, std::vector<unsigned char>& rgb) {
  const PlotPanel& p = figure.panels[k];
  const PlotImage& image = p.images.front();
  const double page_w = figure.width_px, page_h = figure.height_px;
  const double sub_w = page_w / figure.columns, sub_h = page_h / figure.rows;
  const double left = (static_cast<double>(k % figure.columns) + kImageViewport[0]) * sub_w;
  const double right = (static_cast<double>(k % figure.columns) + kImageViewport[1]) * sub_w;
  const double top = (static_cast<double>(k / figure.columns) + 1 - kImageViewport[3]) * sub_h;
  const double bottom = (static_cast<double>(k / figure.columns) + 1 - kImageViewport[2]) * sub_h;
  const double cell_w = (image.x_max - image.x_min) / image.cols,
               cell_h = (image.y_max - image.y_min) / image.rows;
  for (int py = static_cast<int>(std::ceil(top - 0.5)); py + 0.5 < bottom; ++py) {
    // Pixel centres to world coordinates (y grows upwards from the viewport's bottom edge).
    const double wy = p.y_min + (bottom - (py + 0.5)) / (bottom - top) * (p.y_max - p.y_min);
    const double row = std::floor((wy - image.y_min) / cell_h);
    if (row < 0 || row >= image.rows || py < 0 || py >= figure.height_px) continue;
    for (int px = static_cast<int>(std::ceil(left - 0.5)); px + 0.5 < right; ++px) {
      const double wx = p.x_min + (px + 0.5 - left) / (right - left) * (p.x_max - p.x_min);
      const double col = std::floor((wx - image.x_min) / cell_w);
      if (col < 0 || col >= image.cols || px < 0 || px >= figure.width_px) continue;
      const PlotColour c = MapColour(
          image, image.values[static_cast<std::size_t>(row) * image.cols + static_cast<std::size_t>(col)]);
      unsigned char* out = &rgb[(static_cast<std::size_t>(py) * figure.width_px + px) * 3];
      out[0] = c.r, out[1] = c.g, out[2] = c.b;
    }
  }
}

void DrawColourBar(const PlotImage& image) {
  PLFLT width = 0, height = 0;
  const PLINT label_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
  const std::string label = Escaped(image.colour_bar_label);
  const char* labels[1] = {label.c_str()};
  const char* axis_opts[1] = {"bcvtm"};
  const PLFLT ticks[1] = {0};
  const PLINT sub_ticks[1] = {0};
  const PLINT num_values[1] = {2};
  const PLFLT range[2] = {image.value_min, image.value_max};
  const PLFLT* values[1] = {range};
  plcol0(kAxesIndex);
  plcolorbar(&width, &height, PL_COLORBAR_IMAGE | PL_COLORBAR_LABEL_RIGHT,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.03, 0, 0.04, 1,
             kBackgroundIndex, kAxesIndex, 1, 0, 0, kAxesIndex, 1, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, num_values, values);
}

void DrawLegend(const PlotPanel& p) {
  std::vector<std::string> names;
  std::vector<PLINT> opts, text_colours, line_colours, line_styles;
  std::vector<PLFLT> line_widths;
  for (const PlotLine& line : p.lines) {
    if (line.name.empty()) continue;
    names.push_back(Escaped(line.name));
    opts.push_back(PL_LEGEND_LINE);
    text_colours.push_back(kAxesIndex);
    line_colours.push_back(kLegendIndex + static_cast<PLINT>(line_colours.size()));
    line_styles.push_back(1);
    line_widths.push_back(line.width * 2);
  }
  if (names.empty()) return;
  std::vector<const char*> text;
  for (const std::string& name : names) text.push_back(name.c_str());
  PLFLT width = 0, height = 0;
  plcol0(kAxesIndex);
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE | PL_POSITION_VIEWPORT, 0.02, 0.02, 0.08,
           kBackgroundIndex, kAxesIndex, 1, 0, 0, static_cast<PLINT>(names.size()), opts.data(), 1.0, 0.8,
           2.0, 0, text_colours.data(), text.data(), nullptr, nullptr, nullptr, nullptr, line_colours.data(),
           line_styles.data(), line_widths.data(), nullptr, nullptr, nullptr, nullptr);
}

void DrawPanel(const PlotPanel& p) {
  const bool colour_bar = !p.images.empty() && !p.images.front().colour_bar_label.empty();
  if (!p.images.empty()) {
    plvpor(kImageViewport[0], kImageViewport[1], kImageViewport[2], kImageViewport[3]);
  } else if (p.equal_scale) {
    plvasp(std::abs((p.y_max - p.y_min) / (p.x_max - p.x_min)));
  } else {
    plvsta();
  }
  plwind(p.x_min, p.x_max, p.y_min, p.y_max);
  for (const PlotImage& image : p.images) SetColourMap(image);
  for (const PlotBars& bars : p.bars) {
    for (std::size_t i = 0; i < bars.heights.size(); ++i) {
      if (!(bars.heights[i] > 0)) continue;
      PLFLT x[5] = {bars.edges[i], bars.edges[i + 1], bars.edges[i + 1], bars.edges[i], bars.edges[i]};
      PLFLT y[5] = {0, 0, bars.heights[i], bars.heights[i], 0};
      UseColour(bars.fill);
      plfill(4, x, y);
      UseColour(bars.outline);
      plline(5, x, y);
    }
  }
  for (const PlotSegments& s : p.segments) {
    UseColour(s.colour);
    plwidth(s.width);
    for (std::size_t i = 0; i < s.x0.size(); ++i) pljoin(s.x0[i], s.y0[i], s.x1[i], s.y1[i]);
    plwidth(1);
  }
  int named = 0;
  for (const PlotLine& line : p.lines) {
    if (!line.name.empty() && p.legend) {
      const PLINT index = kLegendIndex + named++;
      plscol0(index, line.colour.r, line.colour.g, line.colour.b);
      plcol0(index);
    } else {
      UseColour(line.colour);
    }
    plwidth(line.width);
    plline(static_cast<PLINT>(line.x.size()), line.x.data(), line.y.data());
    plwidth(1);
  }
  for (const PlotPoints& points : p.points) {
    UseColour(points.colour);
    plssym(0, points.size);
    // Hershey 17 is a filled circle; 1 a dot.
    plpoin(static_cast<PLINT>(points.x.size()), points.x.data(), points.y.data(), points.dots ? 1 : 17);
    plssym(0, 1);
  }
  for (const PlotText& t : p.texts) {
    UseColour(t.colour);
    plptex(t.x, t.y, 1, 0, t.justification, Escaped(t.text).c_str());
  }
  // Axes last, so that no layer hides them.
  plcol0(kAxesIndex);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(Escaped(p.x_label).c_str(), Escaped(p.y_label).c_str(), Escaped(p.title).c_str());
  if (colour_bar) DrawColourBar(p.images.front());
  if (p.legend) DrawLegend(p);
}

// Draws into rgb (height x width x 3, white to start). Returns PLplot's own error message, empty when none.
std::string Draw(const PlotFigure& figure, std::vector<unsigned char>& rgb) {
  PLINT previous = 0, stream = 0;
  plgstrm(&previous);
  plmkstrm(&stream);
  if (stream < 0) return "no free PLplot stream";
  // plabort writes its message here instead of printing it; we check after drawing.
  PLINT code = 0;
  char message[1024] = "";
  plsError(&code, message);
  plsexit(ThrowOnPlplotExit);
  std::string error;
  try {
    // An unknown device makes plinit prompt on stdin for another: make sure it is there first.
    if (!HasDevice("memcairo")) {
      error = std::string("the memcairo device is not available (Debian package plplot-driver-cairo)") +
              (code != 0 ? std::string(": ") + message : "");
    } else {
      plsdev("memcairo");
      plsmem(figure.width_px, figure.height_px, rgb.data());
      // Background white, axes black, the rest set per layer.
      std::vector<PLINT> r(kNumColours0, 0), g(kNumColours0, 0), b(kNumColours0, 0);
      r[kBackgroundIndex] = g[kBackgroundIndex] = b[kBackgroundIndex] = 255;
      plscmap0(r.data(), g.data(), b.data(), kNumColours0);
      plssub(figure.columns, figure.rows);
      plinit();
      plschr(0, figure.text_scale);
      for (std::size_t k = 0; k < figure.panels.size(); ++k) {
        pladv(static_cast<PLINT>(k + 1));
        DrawPanel(figure.panels[k]);
      }
      if (code != 0) error = message;
    }
    plend1();
  } catch (const PlplotExit& e) {
    error = e.what();
    plend1();
  }
  plsexit(nullptr);
  plsstrm(previous);
  return error;
}

}  // namespace

std::vector<PlotColour> HeatColourMap() { return {{0, 0, 0}, {255, 0, 0}, {255, 230, 0}}; }

void PlotFigure::Check() const {
  MOCAP_CHECK(width_px >= 64 && width_px <= 8192 && height_px >= 64 && height_px <= 8192,
              "figure: width_px and height_px must be in [64, 8192], got " << width_px << " x " << height_px);
  MOCAP_CHECK(columns >= 1 && rows >= 1, "figure: columns and rows must be at least 1");
  MOCAP_CHECK(text_scale > 0 && text_scale <= 10,
              "figure: text_scale must be in (0, 10], got " << text_scale);
  MOCAP_CHECK(panels.size() <= static_cast<std::size_t>(columns) * rows,
              "figure: " << panels.size() << " panels for " << columns << " x " << rows << " cells");
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& p = panels[k];
    MOCAP_CHECK(std::isfinite(p.x_min) && std::isfinite(p.x_max) && std::isfinite(p.y_min) &&
                    std::isfinite(p.y_max) && p.x_min != p.x_max && p.y_min != p.y_max,
                "figure: panels[" << k << "]: the window must be finite and not empty");
    for (const PlotPoints& q : p.points)
      MOCAP_CHECK(q.x.size() == q.y.size(), "figure: panels[" << k << "].points: x and y differ in length");
    for (const PlotSegments& s : p.segments)
      MOCAP_CHECK(s.x0.size() == s.y0.size() && s.x0.size() == s.x1.size() && s.x0.size() == s.y1.size(),
                  "figure: panels[" << k << "].segments: x0, y0, x1, y1 differ in length");
    for (const PlotBars& b : p.bars)
      MOCAP_CHECK(b.edges.size() == b.heights.size() + 1,
                  "figure: panels[" << k << "].bars: edges must be one more than heights");
    for (const PlotLine& l : p.lines)
      MOCAP_CHECK(l.x.size() == l.y.size(), "figure: panels[" << k << "].lines: x and y differ in length");
    if (p.legend) {
      const auto named =
          std::count_if(p.lines.begin(), p.lines.end(), [](const PlotLine& l) { return !l.name.empty(); });
      MOCAP_CHECK(named <= kMaxLegendEntries, "figure: panels[" << k << "]: " << named
                                                                << " named lines, a legend holds at most "
                                                                << kMaxLegendEntries);
    }
    MOCAP_CHECK(p.images.size() <= 1, "figure: panels[" << k << "]: at most one image");
    MOCAP_CHECK(p.images.empty() || !p.equal_scale,
                "figure: panels[" << k << "]: a panel with an image fills its viewport (equal_scale false)");
    for (const PlotImage& m : p.images) {
      MOCAP_CHECK(m.rows >= 1 && m.cols >= 1 &&
                      m.values.size() == static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols),
                  "figure: panels[" << k << "].images: values must hold rows * cols = " << m.rows << " * "
                                    << m.cols << " numbers, got " << m.values.size());
      MOCAP_CHECK(std::all_of(m.values.begin(), m.values.end(),
                              [](double v) { return std::isfinite(v) || std::isnan(v); }),
                  "figure: panels[" << k << "].images: values must be finite or NaN (no value)");
      MOCAP_CHECK(std::isfinite(m.x_min) && std::isfinite(m.x_max) && std::isfinite(m.y_min) &&
                      std::isfinite(m.y_max) && m.x_min != m.x_max && m.y_min != m.y_max,
                  "figure: panels[" << k << "].images: the rectangle must be finite and not empty");
      MOCAP_CHECK(std::isfinite(m.value_min) && std::isfinite(m.value_max) && m.value_min < m.value_max,
                  "figure: panels[" << k << "].images: value_min must be below value_max, got " << m.value_min
                                    << ", " << m.value_max);
      MOCAP_CHECK(m.colour_map.size() >= 2,
                  "figure: panels[" << k << "].images: the colour map needs at least two colours");
    }
  }
}

void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure) {
  figure.Check();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(figure.width_px) * figure.height_px * 3, 255);
  for (std::size_t k = 0; k < figure.panels.size(); ++k)
    if (!figure.panels[k].images.empty()) PaintImage(figure, k, rgb);
  std::string error;
  {
    const std::lock_guard<std::mutex> lock(PlplotMutex());
    error = Draw(figure, rgb);
  }
  if (!error.empty()) throw Error(path.string(), "", "PLplot: " + error);
  cv::Mat bgr;
  cv::cvtColor(cv::Mat(figure.height_px, figure.width_px, CV_8UC3, rgb.data()), bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw Error(path.string(), "", "could not encode the PNG");
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace mocap::apps
