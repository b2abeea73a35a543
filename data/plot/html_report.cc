#include "data/plot/html_report.h"

#include <sstream>

#include "data/plot/plot_writer.h"

namespace adaptune::plot {
namespace {

std::string Html(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

constexpr const char* kStyle =
    "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1000px;"
    "color:#222;line-height:1.4}"
    "h1{font-size:1.6em;border-bottom:2px solid #1f77b4}h2{font-size:1.25em;margin-top:2em}"
    "pre{background:#f5f5f5;padding:.8em;overflow-x:auto;font-size:.85em}"
    "table{border-collapse:collapse;margin:1em 0;font-size:.9em}"
    "th,td{border:1px solid #bbb;padding:.25em .6em;text-align:left;vertical-align:top}"
    "th{background:#eef3f8}"
    "caption{text-align:left;font-weight:bold;padding-bottom:.3em}"
    "figure{margin:1.5em 0}figure img{width:100%;height:auto;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}";

void WriteTable(const ReportTable& t, std::ostream& o) {
  o << "<table>\n";
  if (!t.caption.empty()) o << "<caption>" << Html(t.caption) << "</caption>\n";
  o << "<tr>";
  for (const auto& h : t.header) o << "<th>" << Html(h) << "</th>";
  o << "</tr>\n";
  for (const auto& row : t.rows) {
    o << "<tr>";
    for (const auto& c : row) o << "<td>" << Html(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
}

void WriteFigure(const ReportFigure& f, std::ostream& o) {
  o << "<figure>\n<img src=\"" << Html(f.svg) << "\" alt=\"" << Html(f.title) << "\">\n"
    << "<figcaption><b>" << Html(f.title) << ".</b> " << Html(f.description) << " (<a href=\""
    << Html(f.png) << "\">PNG</a>, <a href=\"" << Html(f.svg) << "\">SVG</a>)</figcaption>\n"
    << "</figure>\n";
}

}  // namespace

std::vector<ReportFigure> ReportFigures(const std::vector<Figure>& figures,
                                        const std::string& folder) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  std::vector<ReportFigure> out;
  for (const auto& f : figures)
    out.push_back({f.title, f.description, prefix + f.name + Extension(ImageFormat::kSvg),
                   prefix + f.name + Extension(ImageFormat::kPng)});
  return out;
}

std::string HtmlReport(const ReportPage& page) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << Html(page.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>"
    << Html(page.title) << "</h1>\n";
  if (!page.tool.empty()) o << "<p>Written by " << Html(page.tool) << ".</p>\n";
  for (const auto& s : page.sections) {
    o << "<h2>" << Html(s.heading) << "</h2>\n";
    if (!s.text.empty()) o << "<pre>" << Html(s.text) << "</pre>\n";
    for (const auto& t : s.tables) WriteTable(t, o);
    for (const auto& f : s.figures) WriteFigure(f, o);
  }
  if (!page.artefacts.empty()) {
    o << "<h2>Files</h2>\n<ul>\n";
    for (const auto& a : page.artefacts)
      o << "<li><a href=\"" << Html(a.href) << "\">" << Html(a.href) << "</a>"
        << (a.label.empty() ? "" : " &mdash; " + Html(a.label)) << "</li>\n";
    o << "</ul>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace adaptune::plot
