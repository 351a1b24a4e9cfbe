#pragma once
/// @file
/// A contact sheet: pictures in a grid of equal tiles, each labelled with lines of text below
/// it (a study's variants and their parameters), drawn with Cairo. Cairo stays in the .cpp.

#include <string>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::render {

struct SheetTile {
  const Image* image = nullptr;    ///< scaled to fit the tile's picture area; null: a grey box
  std::vector<std::string> lines;  ///< the label, below the picture
};

struct SheetStyle {
  int columns = 4;
  int tile_width = 320, picture_height = 180;  ///< pixels; the label band is added below
  double font = 12;
  int margin = 8;
};

/// The sheet (opaque RGBA, white background): tiles left to right, top to bottom. Each picture
/// keeps its aspect ratio, centred in its area; the label band holds as many lines as the
/// longest label.
Image ContactSheet(const std::vector<SheetTile>& tiles, const SheetStyle& style = {});

}  // namespace crashreel::render
