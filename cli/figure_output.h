// `--plot DIR` and `--html DIR` of the subcommands: figures (SVG and PNG) into DIR, and an HTML
// report (index.html with the brief report, tables, the figures and links to the outputs).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "data/figure.h"
#include "data/plot/html_report.h"

namespace adaptune::cli {

struct FigureOutputOptions {
  std::string plot_dir;  // --plot: folder for the figures; empty = none
  std::string html_dir;  // --html: folder for index.html and its figures; empty = none
  // When set, receives the figures drawn into plot_dir (paths relative to plot_dir).
  std::vector<plot::ReportFigure>* drawn = nullptr;
  bool Any() const { return !plot_dir.empty() || !html_dir.empty(); }
};

void AddFigureOptions(CLI::App& app, FigureOutputOptions& options);

// Throws std::invalid_argument (exit 2) naming the flag when a folder is a file. Called before
// a (possibly long) run.
void CheckFigureOutputs(const FigureOutputOptions& options);

// What the HTML report holds besides the figures.
struct ReportContent {
  std::string title;  // e.g. "adaptune simulate"
  std::string text;   // the brief report as printed
  std::vector<plot::ReportTable> tables;
  std::vector<std::string> outputs;  // files the command wrote (linked, relative to the page)
};

// Builds the figures (only when a folder is given) and writes them into --plot DIR and, with
// --html DIR, into that folder with index.html. Each folder's files are written all or nothing.
// Throws std::runtime_error when a file cannot be written.
void WriteFigureOutputs(const FigureOutputOptions& options,
                        const std::function<std::vector<plot::Figure>()>& build,
                        const ReportContent& content);

// "adaptune VERSION".
std::string ToolName();

}  // namespace adaptune::cli
