// A figure as data: panels of series with titles, axis labels (with units) and legend entries.
// The layers that compute results (simulate, identify, poles, design) assemble figures; a writer
// (data/plot/plot_writer.h) draws them. Nothing here knows a plotting library.
#pragma once

#include <string>
#include <vector>

namespace adaptune::plot {

// Marker shapes for kPoints series.
enum class Marker { kCircle, kCross, kSquare, kTriangle, kDiamond, kPlus, kStar, kDot };

// One data series of a panel.
struct Series {
  enum class Style {
    kLine,     // polyline through (x, y)
    kPoints,   // a marker at each (x, y)
    kBars,     // a bar from 0 to y at each x, `bar_width` wide; `y_error` drawn as ±error bars
    kPolygon,  // a closed, lightly filled region with (x, y) as its corners
  };
  std::string label;  // legend entry; empty = not in the legend
  Style style = Style::kLine;
  std::vector<double> x, y;
  std::vector<double> y_error;  // kBars / kPoints: ± half-lengths of error bars [y unit]; optional
  Marker marker = Marker::kCircle;
  bool dashed = false;     // kLine: dashed line
  int color = -1;          // palette index (0..kPaletteSize-1); -1 = the series' index
  double bar_width = 0.8;  // kBars: width [x unit]
};

// One set of axes.
struct Panel {
  std::string title;
  std::string x_label;  // with its unit, e.g. "time [s]"
  std::string y_label;  // with its unit, e.g. "error [m]"
  std::vector<Series> series;
  bool log_y = false;       // logarithmic y axis (non-positive values are left out)
  bool log_x = false;       // logarithmic x axis (non-positive values are left out)
  bool equal_axes = false;  // same scale on x and y (s-plane maps)
  // Names of categories at x = 0, 1, ... (bar charts): written under the axis instead of numbers.
  std::vector<std::string> x_categories;
  // Axis limits; NaN-free ranges with lo < hi replace the automatic range of that axis.
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  bool HasXRange() const { return x_min < x_max; }
  bool HasYRange() const { return y_min < y_max; }
};

// A figure: panels in a grid of `columns` columns, filled row by row.
struct Figure {
  std::string name;         // file stem, e.g. "simulate_errors" (letters, digits, '_', '-')
  std::string title;        // the figure's caption in reports
  std::string description;  // one or two sentences on what it shows (reports)
  std::vector<Panel> panels;
  int columns = 1;
  int width_px = 960;
  int height_px = 0;  // 0 = 320 per row of panels, at least 480
};

constexpr int kPaletteSize = 8;

}  // namespace adaptune::plot
