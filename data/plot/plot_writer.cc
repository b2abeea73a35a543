#include "data/plot/plot_writer.h"

#include <plplot.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace adaptune::plot {
namespace {

namespace fs = std::filesystem;

// Colour map 0: 0 background, 1 axes and text, 2.. the series' palette, then the same palette
// translucent for filled regions.
constexpr int kBackground = 0, kForeground = 1, kFirstSeries = 2,
              kFirstFill = kFirstSeries + kPaletteSize;
constexpr unsigned char kPalette[kPaletteSize][3] = {
    {31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
    {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127}};
constexpr double kFillAlpha = 0.18;

int SeriesColour(const Series& s, std::size_t index) {
  const int c = s.color >= 0 ? s.color : static_cast<int>(index);
  return kFirstSeries + c % kPaletteSize;
}

// PLplot treats '#' as its escape character.
std::string Escaped(const std::string& text) {
  std::string out;
  for (char ch : text) {
    out += ch;
    if (ch == '#') out += '#';
  }
  return out;
}

const char* MarkerGlyph(Marker m) {
  switch (m) {
    case Marker::kCircle:
      return "●";
    case Marker::kCross:
      return "×";
    case Marker::kSquare:
      return "■";
    case Marker::kTriangle:
      return "▲";
    case Marker::kDiamond:
      return "◆";
    case Marker::kPlus:
      return "+";
    case Marker::kStar:
      return "★";
    case Marker::kDot:
      return "·";
  }
  return "●";
}

void CheckFigure(const Figure& f) {
  if (f.panels.empty())
    throw std::invalid_argument("figure '" + f.name + "': no panels; expected at least one");
  if (f.name.empty() ||
      f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                               "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
    throw std::invalid_argument("figure name '" + f.name +
                                "': expected letters, digits, '_' and '-' only");
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      if (s.x.size() != s.y.size() || (!s.y_error.empty() && s.y_error.size() != s.y.size()))
        throw std::invalid_argument("figure '" + f.name + "', panel '" + p.title + "', series '" +
                                    s.label + "': " + std::to_string(s.x.size()) + " x, " +
                                    std::to_string(s.y.size()) + " y and " +
                                    std::to_string(s.y_error.size()) +
                                    " y_error values; expected as many x as y (and y_error)");
}

// A coordinate on a (possibly logarithmic) axis; NaN when it cannot be drawn.
double Axis(double v, bool log) {
  if (!std::isfinite(v)) return std::numeric_limits<double>::quiet_NaN();
  if (!log) return v;
  return v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // A drawable range: padded by 4 %, widened when empty or a single value.
  Range Padded(bool pad) const {
    Range r = *this;
    if (!(r.lo <= r.hi)) return {0.0, 1.0};
    if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.hi))) {
      const double d = std::max(1e-9, 0.1 * std::abs(r.hi));
      return {r.lo - d, r.hi + d};
    }
    if (pad) {
      const double d = 0.04 * (r.hi - r.lo);
      r.lo -= d;
      r.hi += d;
    }
    return r;
  }
};

void PanelRanges(const Panel& p, Range* xr, Range* yr) {
  for (const auto& s : p.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.y_error.empty() ? 0.0 : std::abs(s.y_error[i]);
      const double half = s.style == Series::Style::kBars ? 0.5 * s.bar_width : 0.0;
      xr->Add(Axis(s.x[i] - half, p.log_x));
      xr->Add(Axis(s.x[i] + half, p.log_x));
      yr->Add(Axis(s.y[i] - e, p.log_y));
      yr->Add(Axis(s.y[i] + e, p.log_y));
      if (s.style == Series::Style::kBars) yr->Add(Axis(0.0, p.log_y));
    }
  }
  if (!p.x_categories.empty()) {
    xr->Add(-0.5);
    xr->Add(static_cast<double>(p.x_categories.size()) - 0.5);
  }
  *xr = xr->Padded(p.x_categories.empty());
  *yr = yr->Padded(true);
  if (p.HasXRange()) *xr = {Axis(p.x_min, p.log_x), Axis(p.x_max, p.log_x)};
  if (p.HasYRange()) *yr = {Axis(p.y_min, p.log_y), Axis(p.y_max, p.log_y)};
}

// Draws the finite runs of a polyline (a NaN breaks the line).
void DrawLine(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.size() >= 2) plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) {
      flush();
      continue;
    }
    xs.push_back(x[i]);
    ys.push_back(y[i]);
  }
  flush();
}

void DrawSeries(const Panel& p, const Series& s, std::size_t index) {
  std::vector<double> x(s.x.size()), y(s.y.size());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    x[i] = Axis(s.x[i], p.log_x);
    y[i] = Axis(s.y[i], p.log_y);
  }
  const int colour = SeriesColour(s, index);
  plcol0(colour);
  switch (s.style) {
    case Series::Style::kLine:
      pllsty(s.dashed ? 3 : 1);
      plwidth(1.6);
      DrawLine(x, y);
      pllsty(1);
      plwidth(1.0);
      break;
    case Series::Style::kPoints: {
      std::vector<PLFLT> xs, ys;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isnan(x[i]) && !std::isnan(y[i])) {
          xs.push_back(x[i]);
          ys.push_back(y[i]);
        }
      if (!xs.empty())
        plstring(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), MarkerGlyph(s.marker));
      break;
    }
    case Series::Style::kBars: {
      const double base = Axis(p.log_y ? 1e-300 : 0.0, p.log_y);
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (std::isnan(y[i])) continue;
        const double h = 0.5 * s.bar_width;
        PLFLT bx[4] = {s.x[i] - h, s.x[i] + h, s.x[i] + h, s.x[i] - h};
        PLFLT by[4] = {base, base, y[i], y[i]};
        plcol0(colour);
        plfill(4, bx, by);
        plcol0(kForeground);
        PLFLT ox[5] = {bx[0], bx[1], bx[2], bx[3], bx[0]};
        PLFLT oy[5] = {by[0], by[1], by[2], by[3], by[0]};
        plline(5, ox, oy);
      }
      break;
    }
    case Series::Style::kPolygon: {
      std::vector<PLFLT> xs, ys;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isnan(x[i]) && !std::isnan(y[i])) {
          xs.push_back(x[i]);
          ys.push_back(y[i]);
        }
      if (xs.size() >= 3) {
        plcol0(kFirstFill + (colour - kFirstSeries));
        plfill(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
        plcol0(colour);
        xs.push_back(xs[0]);
        ys.push_back(ys[0]);
        plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      }
      break;
    }
  }
  if (!s.y_error.empty() && !p.log_y) {
    std::vector<PLFLT> xs, lo, hi;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(s.y_error[i])) {
        xs.push_back(x[i]);
        lo.push_back(y[i] - std::abs(s.y_error[i]));
        hi.push_back(y[i] + std::abs(s.y_error[i]));
      }
    plcol0(kForeground);
    plwidth(1.4);
    if (!xs.empty()) plerry(static_cast<PLINT>(xs.size()), xs.data(), lo.data(), hi.data());
    plwidth(1.0);
  }
}

void DrawLegend(const Panel& p) {
  std::vector<PLINT> opts, colours, styles, fill_colours, patterns, numbers;
  std::vector<PLFLT> widths, scales, fill_scales, fill_widths;
  std::vector<std::string> texts;
  std::vector<const char*> text_ptrs, symbols;
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const Series& s = p.series[i];
    if (s.label.empty()) continue;
    const int colour = SeriesColour(s, i);
    const bool line = s.style == Series::Style::kLine;
    const bool box = s.style == Series::Style::kBars || s.style == Series::Style::kPolygon;
    opts.push_back(line ? PL_LEGEND_LINE : box ? PL_LEGEND_COLOR_BOX : PL_LEGEND_SYMBOL);
    colours.push_back(colour);
    styles.push_back(s.dashed ? 3 : 1);
    widths.push_back(1.6);
    fill_colours.push_back(s.style == Series::Style::kPolygon ? kFirstFill + (colour - kFirstSeries)
                                                              : colour);
    patterns.push_back(0);
    fill_scales.push_back(0.8);
    fill_widths.push_back(1.0);
    scales.push_back(1.0);
    numbers.push_back(1);
    symbols.push_back(MarkerGlyph(s.marker));
    texts.push_back(Escaped(s.label));
  }
  if (texts.empty()) return;
  for (const auto& t : texts) text_ptrs.push_back(t.c_str());
  std::vector<PLINT> text_colours(texts.size(), kForeground);
  PLFLT w = 0, h = 0;
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.01, 0.01, 0.06, kBackground,
           kForeground, 1, 0, 0, static_cast<PLINT>(texts.size()), opts.data(), 0.8, 0.75, 1.6, 0.0,
           text_colours.data(), text_ptrs.data(), fill_colours.data(), patterns.data(),
           fill_scales.data(), fill_widths.data(), colours.data(), styles.data(), widths.data(),
           colours.data(), scales.data(), numbers.data(), symbols.data());
}

void DrawPanel(const Panel& p) {
  Range xr, yr;
  PanelRanges(p, &xr, &yr);
  pladv(0);
  plschr(0.0, 0.85);
  if (p.equal_axes) {
    // Same scale on both axes: widen the narrower range to the viewport's aspect ratio.
    plvsta();
    PLFLT x0, x1, y0, y1;
    plgvpd(&x0, &x1, &y0, &y1);
    PLFLT sx0, sx1, sy0, sy1;
    plgspa(&sx0, &sx1, &sy0, &sy1);
    const double aspect = ((y1 - y0) * (sy1 - sy0)) / ((x1 - x0) * (sx1 - sx0));
    const double want_h = (xr.hi - xr.lo) * aspect;
    if (want_h > yr.hi - yr.lo) {
      const double c = 0.5 * (yr.lo + yr.hi);
      yr = {c - 0.5 * want_h, c + 0.5 * want_h};
    } else {
      const double want_w = (yr.hi - yr.lo) / aspect, c = 0.5 * (xr.lo + xr.hi);
      xr = {c - 0.5 * want_w, c + 0.5 * want_w};
    }
  } else {
    plvsta();
  }
  plwind(xr.lo, xr.hi, yr.lo, yr.hi);
  plcol0(kForeground);
  // Grid first (light), then the series, then the frame and numbers on top.
  pllsty(2);
  plcol0(kFirstSeries + 7);
  plwidth(0.4);
  // ... with the zero lines (x = 0, y = 0) of linear axes.
  plbox(p.x_categories.empty() ? (p.log_x ? "gl" : "ga") : "", 0.0, 0, p.log_y ? "gl" : "ga", 0.0,
        0);
  plwidth(1.0);
  pllsty(1);
  for (std::size_t i = 0; i < p.series.size(); ++i) DrawSeries(p, p.series[i], i);
  plcol0(kForeground);
  const std::string xopt = p.x_categories.empty() ? (p.log_x ? "bcnstl" : "bcnst") : "bc";
  const std::string yopt = p.log_y ? "bcnstvl" : "bcnstv";
  plbox(xopt.c_str(), 0.0, 0, yopt.c_str(), 0.0, 0);
  for (std::size_t i = 0; i < p.x_categories.size(); ++i) {
    const double pos = (static_cast<double>(i) - xr.lo) / (xr.hi - xr.lo);
    plmtex("b", 1.4, pos, 0.5, Escaped(p.x_categories[i]).c_str());
  }
  pllab(Escaped(p.x_label).c_str(), Escaped(p.y_label).c_str(), Escaped(p.title).c_str());
  DrawLegend(p);
}

// Cairo numbers surfaces, clip paths, patterns, ... with counters global to the process
// ("surface196" in one drawing, "surface399" in the next); renumbered in order of appearance, the
// same figure gives the same bytes.
std::string NormalisedSvgIds(const std::string& svg) {
  static const char* const kPrefixes[] = {"surface", "clip", "image", "pattern", "mask", "source"};
  std::map<std::string, int> numbers;
  std::string out;
  out.reserve(svg.size());
  for (std::size_t i = 0; i < svg.size();) {
    bool replaced = false;
    if (i > 0 && (svg[i - 1] == '"' || svg[i - 1] == '#' || svg[i - 1] == '(')) {
      for (const char* prefix : kPrefixes) {
        const std::size_t n = std::char_traits<char>::length(prefix);
        if (svg.compare(i, n, prefix) != 0) continue;
        std::size_t j = i + n;
        while (j < svg.size() && std::isdigit(static_cast<unsigned char>(svg[j]))) ++j;
        if (j == i + n) continue;
        const std::string id = svg.substr(i, j - i);
        const std::string kind(prefix);
        auto it = numbers.find(id);
        if (it == numbers.end()) {
          int count = 0;
          for (const auto& [k, v] : numbers)
            if (k.compare(0, n, kind) == 0 && k.size() > n &&
                std::isdigit(static_cast<unsigned char>(k[n])))
              ++count;
          it = numbers.emplace(id, count + 1).first;
        }
        out += kind + std::to_string(it->second);
        i = j;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += svg[i++];
  }
  return out;
}

void NormaliseSvgFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  const std::string svg = NormalisedSvgIds(text.str());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << svg;
  if (!out) throw std::runtime_error(path + ": cannot rewrite the SVG file");
}

}  // namespace

const char* Extension(ImageFormat format) { return format == ImageFormat::kSvg ? ".svg" : ".png"; }

void DrawFigure(const Figure& figure, const std::string& path, ImageFormat format) {
  CheckFigure(figure);
  const int columns = std::max(1, figure.columns);
  const int rows = static_cast<int>((figure.panels.size() + columns - 1) / columns);
  const int height = figure.height_px > 0 ? figure.height_px : std::max(480, 320 * rows);
  PLINT stream = 0;
  plmkstrm(&stream);
  plsdev(format == ImageFormat::kSvg ? "svgcairo" : "pngcairo");
  plsfnam(path.c_str());
  plspage(0.0, 0.0, figure.width_px, height, 0, 0);
  plscmap0n(kFirstFill + kPaletteSize);
  plscol0(kBackground, 255, 255, 255);
  plscol0(kForeground, 0, 0, 0);
  for (int i = 0; i < kPaletteSize; ++i) {
    plscol0(kFirstSeries + i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
    plscol0a(kFirstFill + i, kPalette[i][0], kPalette[i][1], kPalette[i][2], kFillAlpha);
  }
  plssub(columns, rows);
  plinit();
  plfontld(1);
  for (const auto& panel : figure.panels) DrawPanel(panel);
  plend1();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) == 0)
    throw std::runtime_error(path + ": the plotting library wrote no image");
  if (format == ImageFormat::kSvg) NormaliseSvgFile(path);
}

std::vector<std::string> WriteFigures(const std::vector<Figure>& figures, const std::string& dir) {
  for (const auto& f : figures) CheckFigure(f);
  const fs::path target(dir);
  const fs::path tmp =
      fs::path(target.string() + ".tmp." + std::to_string(::getpid())).lexically_normal();
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  std::vector<std::string> names;
  try {
    for (const auto& f : figures)
      for (const ImageFormat format : {ImageFormat::kSvg, ImageFormat::kPng}) {
        const std::string name = f.name + Extension(format);
        DrawFigure(f, (tmp / name).string(), format);
        names.push_back(name);
      }
    fs::create_directories(target);
    for (const auto& name : names) fs::rename(tmp / name, target / name);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp, ec);
  return names;
}

}  // namespace adaptune::plot
