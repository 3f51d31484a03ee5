// Figure files (docs/figures.md): one drawn keyframe, 2D joints in image pixels (y down) and bones, unlabeled.
#pragma once

#include <string>

#include "keysketch/core/figure.h"
#include "keysketch/core/result.h"

namespace keysketch::io {

// Reads a figure file and checks it with ValidateFigure; messages name the file and the place.
Result<Figure> ReadFigure(const std::string& path);
Result<Figure> ParseFigure(const std::string& json_text, const std::string& name);
// The figure as figure-file JSON text.
std::string FigureToJson(const Figure& figure);

}  // namespace keysketch::io
