#pragma once
// A pass over an ASCII DXF that finds what assimp 5.2's DXF importer drops or gets wrong, so
// the loader can say so (and put back what is simple to put back). It reads the same group
// code / value pairs as assimp and follows its choices (see shared/reference/formats.md).

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace crashreel::internal {

struct DxfScan {
  bool has_section = false;  // any "0 SECTION": false means this is no DXF at all
  // Entity type -> how many assimp drops, in ENTITIES and in the BLOCKs that ENTITIES inserts.
  std::map<std::string, std::size_t> dropped;
  // assimp turns a polyline's vertices into segments (0,1),(2,3),...: (1,2),(3,4),... are
  // lost. Byte ranges [begin, end) of the interior VERTEX entities that, given to assimp twice,
  // make it keep every segment; ascending.
  std::vector<std::pair<std::size_t, std::size_t>> doubled_vertices;
  // Other problems, each a sentence starting "DXF: " (no file name).
  std::vector<std::string> notes;
};

DxfScan ScanDxf(std::string_view text);

// `text` with `scan.doubled_vertices` written twice, for assimp to read instead of the file.
std::string DoublePolylineVertices(std::string_view text, const DxfScan& scan);

// "DXF: 3 CIRCLE, 1 LWPOLYLINE entities dropped (assimp does not import them)", or "" when
// nothing was dropped.
std::string DroppedSummary(const DxfScan& scan);

}  // namespace crashreel::internal
