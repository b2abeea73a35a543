// Draws figures (data/figure.h) to SVG and PNG files with PLplot's cairo drivers.
#pragma once

#include <string>
#include <vector>

#include "data/figure.h"

namespace adaptune::plot {

enum class ImageFormat { kSvg, kPng };

// ".svg" or ".png".
const char* Extension(ImageFormat format);

// Draws `figure` into `path` (the file's format given by `format`). Deterministic: the same
// figure gives the same bytes (SVG) on the same machine. Throws std::invalid_argument for a
// figure without panels, a series whose x, y (and y_error) sizes differ or an invalid name, and
// std::runtime_error when the file could not be written. Not thread-safe (PLplot keeps global
// state): draw from one thread at a time.
void DrawFigure(const Figure& figure, const std::string& path, ImageFormat format);

// Draws every figure into `dir` as NAME.svg and NAME.png, all or nothing: every file is drawn
// into a temporary folder beside `dir` first and only then moved into `dir` (created when
// missing), replacing files of the same names. Returns the file names written, in order.
std::vector<std::string> WriteFigures(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace adaptune::plot
