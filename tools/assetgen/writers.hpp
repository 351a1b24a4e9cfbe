#pragma once
/// @file
/// Writers for generated geometry: Wavefront OBJ and AutoCAD R12 ASCII DXF (polyface-mesh
/// POLYLINE and 3DFACE entities, as AutoCAD exports them). Output is byte-for-byte
/// deterministic so checked-in assets can be compared with a fresh generation.

#include <string>
#include <vector>

#include "tools/assetgen/primitives.hpp"

namespace crashreel::assetgen {

/// A named closed part of a model (an OBJ object; a DXF entity).
struct Part {
  std::string name;
  PolyMesh mesh;
  bool as_3dface = false;  ///< DXF: 3DFACE entities instead of one polyface mesh
};

/// One `o name` object per part; coordinates with 4 decimals.
std::string ObjText(const std::vector<Part>& parts, const std::string& comment);
/// All parts on one layer: polyface meshes (flag 64) or 3DFACEs per part.
std::string DxfText(const std::vector<Part>& parts, const std::string& layer);

/// Writes `text` to `path`, creating folders; throws crashreel::Error on failure.
void WriteText(const std::string& path, const std::string& text);

}  // namespace crashreel::assetgen
