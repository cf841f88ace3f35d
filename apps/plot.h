// apps/plot.h — figures drawn with PLplot (its memcairo device: Cairo and Pango into memory, no display) and
// written as PNG: a figure is a grid of panels, each with a world window, axes with tick labels, axis labels,
// a title, and layers of bars, line segments, points and text, drawn in that order.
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

struct PlotPanel {
  std::string title, x_label, y_label;  // Plain text, as PlotText.
  // The world window. A max below its min reverses that axis (values grow leftwards or downwards).
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool equal_scale = false;  // One unit is as long on both axes (a map); else the panel is filled.
  std::vector<PlotBars> bars;
  std::vector<PlotSegments> segments;
  std::vector<PlotPoints> points;
  std::vector<PlotText> texts;
};

struct PlotFigure {
  int width_px = 800, height_px = 600;
  int columns = 1, rows = 1;
  double text_scale = 1;          // Of PLplot's default character height (which grows with the panel).
  std::vector<PlotPanel> panels;  // Row by row from the top left; at most columns * rows.
  // Throws std::invalid_argument naming the field: a size outside [64, 8192] px, a grid below 1 x 1, more
  // panels than cells, a text_scale outside (0, 10], an empty or non-finite window, layers whose vectors
  // differ in length.
  void Check() const;
};

// Draws the figure and writes it to path as an RGB PNG of width_px x height_px, atomically. Throws
// std::invalid_argument from Check(), and mocap::Error naming path when PLplot (or its cairo driver, Debian's
// plplot-driver-cairo) fails or the file cannot be written; no file is left at path then, nor a partial one.
void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure);

}  // namespace mocap::apps
