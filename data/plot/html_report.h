// The HTML report of a run: a self-contained index.html (inline style, no script, no network)
// with the run's summary, tables, figures and links to the files it wrote.
#pragma once

#include <string>
#include <vector>

#include "data/figure.h"

namespace adaptune::plot {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;  // column names with units, e.g. "max|e| [m]"
  std::vector<std::vector<std::string>> rows;
};

// A figure on the page: its SVG shown, its PNG linked (paths relative to index.html).
struct ReportFigure {
  std::string title;
  std::string description;
  std::string svg;
  std::string png;
};

struct ReportLink {
  std::string href;   // relative to index.html
  std::string label;  // what the file is
};

struct ReportSection {
  std::string heading;
  std::string text;  // preformatted (the subcommand's brief report)
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
};

struct ReportPage {
  std::string title;
  std::string tool;  // "adaptune VERSION"
  std::vector<ReportSection> sections;
  std::vector<ReportLink> artefacts;
};

// The figures as drawn by WriteFigures into `folder` (relative to index.html; "" = beside it).
std::vector<ReportFigure> ReportFigures(const std::vector<Figure>& figures,
                                        const std::string& folder);

// index.html's text. Deterministic (no dates or timings unless the sections hold them).
std::string HtmlReport(const ReportPage& page);

}  // namespace adaptune::plot
