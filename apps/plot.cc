#include "apps/plot.h"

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

constexpr PLINT kBackgroundIndex = 0, kAxesIndex = 1, kLayerIndex = 2;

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

void DrawPanel(const PlotPanel& p) {
  if (p.equal_scale) {
    plvasp(std::abs((p.y_max - p.y_min) / (p.x_max - p.x_min)));
  } else {
    plvsta();
  }
  plwind(p.x_min, p.x_max, p.y_min, p.y_max);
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
      PLINT r[3] = {255, 0, 0}, g[3] = {255, 0, 0}, b[3] = {255, 0, 0};
      plscmap0(r, g, b, 3);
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
  }
}

void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure) {
  figure.Check();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(figure.width_px) * figure.height_px * 3, 255);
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
