#pragma once
/// @file
/// Writers for generated geometry: Wavefront OBJ and AutoCAD R12 ASCII DXF (polyface-mesh
/// POLYLINE or 3DFACE entities, as AutoCAD exports them). Output is byte-for-byte deterministic
/// so checked-in assets can be compared with a fresh generation.

#include <string>

#include "tools/assetgen/primitives.hpp"

namespace crashreel::assetgen {

std::string ObjText(const PolyMesh& mesh, const std::string& comment);
/// One POLYLINE polyface mesh (flag 64) on `layer`.
std::string DxfPolyfaceText(const PolyMesh& mesh, const std::string& layer);
/// One 3DFACE entity per face on `layer` (triangles repeat their third vertex).
std::string Dxf3dFaceText(const PolyMesh& mesh, const std::string& layer);

/// Writes `text` to `path`, creating folders; throws crashreel::Error on failure.
void WriteText(const std::string& path, const std::string& text);

}  // namespace crashreel::assetgen
