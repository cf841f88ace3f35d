// apps/plot.h — figures drawn with PLplot (its memcairo device: Cairo and Pango into memory, no display) and
// written as PNG: a figure is a grid of panels, each with a world window, axes with tick labels, axis labels,
// a title, and layers drawn in this order: an image (a matrix of values as a raster through a colour map, with
// an optional colour bar beside the panel), bars, line segments, polylines (with an optional legend), points
// and text.
//
// A figure is described first (PlotFigure, plain data that tests can read) and drawn in one call
// (WritePlotPng), which owns PLplot for that call: PLplot keeps global state (the current stream, the exit and
// abort handlers), so drawing takes a process-wide lock, makes a stream of its own and ends it before it
// returns. PLplot errors that would exit the process (plexit) or only print a warning (plabort) become a
// mocap::Error naming the PNG. The PNG is encoded in memory and written atomically (core/io/file_util.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mocap::apps {

struct PlotColour {
  std::uint8_t r = 0, g = 0, b = 0;
};

inline constexpr PlotColour kPlotBlack{0, 0, 0};
inline constexpr PlotColour kPlotRed{200, 30, 30};
inline constexpr PlotColour kPlotBlue{40, 90, 200};
inline constexpr PlotColour kPlotLightBlue{140, 170, 225};
inline constexpr PlotColour kPlotGrey{150, 150, 150};

struct PlotPoints {
  std::vector<double> x, y;  // Same length.
  PlotColour colour;
  double size = 1;    // Symbol size, relative to PLplot's default.
  bool dots = false;  // Single-pixel dots (for clouds of thousands) rather than filled circles.
};

struct PlotSegments {
  std::vector<double> x0, y0, x1, y1;  // One segment per index, all the same length.
  PlotColour colour;
  double width = 1;  // Line width, relative to PLplot's default.
};

struct PlotText {
  double x = 0, y = 0;  // The reference point, world units; the text is centred on it vertically.
  std::string text;     // Plain text: PLplot's escape character '#' is escaped for it.
  PlotColour colour;
  double justification = 0;  // Where along the text the reference point is: 0 its start, 1 its end.
};

struct PlotBars {
  std::vector<double> edges;    // num_bars + 1, increasing.
  std::vector<double> heights;  // num_bars; bars rise from y = 0.
  PlotColour fill, outline;
};

// A matrix of values drawn as a raster into a rectangle of the panel's world window: cell (row, col) covers
// x in [x_min + col * dx, x_min + (col + 1) * dx] and y in [y_min + row * dy, ...] with dx = (x_max - x_min) /
// cols, dy = (y_max - y_min) / rows, so row 0 is at y_min (the bottom when the axis grows upwards). Values are
// mapped linearly from [value_min, value_max] onto the colour map (control colours evenly spaced, linear in
// RGB between them); values outside that range take the end colours. Parts outside the window are clipped.
// A panel with an image has a fixed viewport (room for the colour bar on the right) and fills it (no
// equal_scale); the raster is painted at the page's pixel resolution, each pixel the colour of the cell under
// its centre (nearest cell), beneath every other layer and the axes.
struct PlotImage {
  int rows = 0, cols = 0;
  std::vector<double> values;  // rows * cols, row-major; finite, or NaN for a cell with no value.
  PlotColour missing_colour{255, 255, 255};  // NaN cells.
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double value_min = 0, value_max = 1;  // value_min < value_max.
  std::vector<PlotColour> colour_map;   // At least two control colours, for value_min first.
  // When not empty, a colour bar right of the panel spans [value_min, value_max] with tick labels and this
  // label (plain text, as PlotText).
  std::string colour_bar_label;
};

// The colour map of cost matrices: black through red to yellow (brighter and redder is higher).
std::vector<PlotColour> HeatColourMap();

// A polyline through (x[k], y[k]).
struct PlotLine {
  std::vector<double> x, y;  // Same length, at least 2 points to show.
  PlotColour colour;
  double width = 1;  // Relative to PLplot's default.
  std::string name;  // In the panel's legend when the panel has one; plain text.
};

struct PlotPanel {
  std::string title, x_label, y_label;  // Plain text, as PlotText.
  // The world window. A max below its min reverses that axis (values grow leftwards or downwards).
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool equal_scale = false;       // One unit is as long on both axes (a map); else the panel is filled.
  std::vector<PlotImage> images;  // At most one.
  std::vector<PlotBars> bars;
  std::vector<PlotSegments> segments;
  std::vector<PlotLine> lines;
  bool legend = false;  // A legend of the named lines, inside the top right corner.
  std::vector<PlotPoints> points;
  std::vector<PlotText> texts;
};

inline constexpr int kMaxLegendEntries = 12;

struct PlotFigure {
  int width_px = 800, height_px = 600;
  int columns = 1, rows = 1;
  double text_scale = 1;          // Of PLplot's default character height (which grows with the panel).
  std::vector<PlotPanel> panels;  // Row by row from the top left; at most columns * rows.
  // Throws std::invalid_argument naming the field: a size outside [64, 8192] px, a grid below 1 x 1, more
  // panels than cells, a text_scale outside (0, 10], an empty or non-finite window, layers whose vectors
  // differ in length, more than one image, an image whose values are not rows * cols finite numbers, whose
  // rectangle is empty, whose value range is empty, or whose colour map has fewer than two colours, more than
  // kMaxLegendEntries named lines in a legend.
  void Check() const;
};

// Draws the figure and writes it to path as an RGB PNG of width_px x height_px, atomically. Throws
// std::invalid_argument from Check(), and mocap::Error naming path when PLplot (or its cairo driver, Debian's
// plplot-driver-cairo) fails or the file cannot be written; no file is left at path then, nor a partial one.
void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure);

}  // namespace mocap::apps
