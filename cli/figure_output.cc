#include "cli/figure_output.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "data/atomic_write.h"
#include "data/plot/plot_writer.h"

#ifndef ADAPTUNE_VERSION
#define ADAPTUNE_VERSION "0.0.0"
#endif

namespace adaptune::cli {
namespace fs = std::filesystem;

std::string ToolName() { return std::string("adaptune ") + ADAPTUNE_VERSION; }

void AddFigureOptions(CLI::App& app, FigureOutputOptions& o) {
  app.add_option("--plot", o.plot_dir, "draw the figures into DIR (SVG and PNG; docs/plots.md)");
  app.add_option("--html", o.html_dir,
                 "write an HTML report DIR/index.html with the figures (self-contained, no "
                 "script)");
}

void CheckFigureOutputs(const FigureOutputOptions& o) {
  for (const auto& [flag, dir] :
       {std::pair<std::string, std::string>{"--plot", o.plot_dir}, {"--html", o.html_dir}}) {
    if (dir.empty()) continue;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw std::invalid_argument(flag + " " + dir + ": exists and is not a folder; expected a " +
                                  "folder (created when missing)");
    // The folder or, when it is missing, its nearest existing ancestor must be a writable
    // folder: found here, before any output is written, so that no other output of the command
    // is left behind when the figures could not be.
    fs::path p = fs::absolute(fs::path(dir), ec).lexically_normal();
    while (!p.empty() && !fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path())
      p = p.parent_path();
    if (!fs::is_directory(p, ec))
      throw std::invalid_argument(flag + " " + dir + ": " + p.string() +
                                  " is not a folder; expected a folder path (created when "
                                  "missing) under an existing folder");
    if (::access(p.c_str(), W_OK) != 0)
      throw std::invalid_argument(flag + " " + dir + ": " + p.string() +
                                  " is not writable; expected a folder this user can write");
  }
}

void WriteFigureOutputs(const FigureOutputOptions& o,
                        const std::function<std::vector<plot::Figure>()>& build,
                        const ReportContent& content) {
  if (!o.Any()) return;
  const std::vector<plot::Figure> figures = build();
  if (!o.plot_dir.empty()) {
    plot::WriteFigures(figures, o.plot_dir);
    if (o.drawn) *o.drawn = plot::ReportFigures(figures, "");
  }
  if (o.html_dir.empty()) return;
  plot::WriteFigures(figures, o.html_dir);
  plot::ReportPage page;
  page.title = content.title;
  page.tool = ToolName();
  plot::ReportSection s;
  s.heading = "Summary";
  s.text = content.text;
  s.tables = content.tables;
  s.figures = plot::ReportFigures(figures, "");
  page.sections.push_back(std::move(s));
  const fs::path html = fs::absolute(o.html_dir).lexically_normal();
  for (const auto& f : content.outputs)
    page.artefacts.push_back(
        {fs::absolute(f).lexically_normal().lexically_relative(html).string(), ""});
  for (const auto& f : figures)
    for (const auto format : {plot::ImageFormat::kSvg, plot::ImageFormat::kPng})
      page.artefacts.push_back({f.name + plot::Extension(format), f.title});
  AtomicWriteText((fs::path(o.html_dir) / "index.html").string(), plot::HtmlReport(page));
}

}  // namespace adaptune::cli
