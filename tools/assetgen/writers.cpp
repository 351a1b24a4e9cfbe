#include "tools/assetgen/writers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/kinematics/error.hpp"

namespace crashreel::assetgen {
namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  return buffer;
}

void Group(std::string* out, int code, const std::string& value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%3d\n", code);
  *out += buffer;
  *out += value;
  *out += '\n';
}

void DxfHeader(std::string* out) {
  Group(out, 0, "SECTION");
  Group(out, 2, "HEADER");
  Group(out, 9, "$ACADVER");
  Group(out, 1, "AC1009");  // R12
  Group(out, 0, "ENDSEC");
  Group(out, 0, "SECTION");
  Group(out, 2, "ENTITIES");
}

void DxfFooter(std::string* out) {
  Group(out, 0, "ENDSEC");
  Group(out, 0, "EOF");
}

}  // namespace

std::string ObjText(const std::vector<Part>& parts, const std::string& comment) {
  std::string out = "# " + comment + "\n";
  std::size_t base = 1;
  for (const Part& part : parts) {
    out += "o " + part.name + "\n";
    for (const auto& v : part.mesh.vertices)
      out += "v " + Number(v.x()) + " " + Number(v.y()) + " " + Number(v.z()) + "\n";
    for (const auto& f : part.mesh.faces) {
      out += "f";
      for (auto i : f) out += " " + std::to_string(i + base);
      out += "\n";
    }
    base += part.mesh.vertices.size();
  }
  return out;
}

namespace {

void Polyface(std::string* out, const PolyMesh& mesh, const std::string& layer) {
  Group(out, 0, "POLYLINE");
  Group(out, 8, layer);
  Group(out, 66, "1");
  Group(out, 10, "0.0");
  Group(out, 20, "0.0");
  Group(out, 30, "0.0");
  Group(out, 70, "64");
  Group(out, 71, std::to_string(mesh.vertices.size()));
  Group(out, 72, std::to_string(mesh.faces.size()));
  for (const auto& v : mesh.vertices) {
    Group(out, 0, "VERTEX");
    Group(out, 8, layer);
    Group(out, 10, Number(v.x()));
    Group(out, 20, Number(v.y()));
    Group(out, 30, Number(v.z()));
    Group(out, 70, "192");  // 128 polyface + 64 mesh vertex
  }
  for (const auto& f : mesh.faces) {
    Group(out, 0, "VERTEX");
    Group(out, 8, layer);
    Group(out, 10, "0.0");
    Group(out, 20, "0.0");
    Group(out, 30, "0.0");
    Group(out, 70, "128");  // face record
    for (std::size_t k = 0; k < f.size(); ++k)
      Group(out, 71 + static_cast<int>(k), std::to_string(f[k] + 1));
  }
  Group(out, 0, "SEQEND");
  Group(out, 8, layer);
}

void Faces3d(std::string* out, const PolyMesh& mesh, const std::string& layer) {
  for (const auto& f : mesh.faces) {
    Group(out, 0, "3DFACE");
    Group(out, 8, layer);
    for (int k = 0; k < 4; ++k) {
      // A triangle repeats its third corner, as AutoCAD writes it.
      const auto& v =
          mesh.vertices[f[std::min<std::size_t>(static_cast<std::size_t>(k), f.size() - 1)]];
      Group(out, 10 + k, Number(v.x()));
      Group(out, 20 + k, Number(v.y()));
      Group(out, 30 + k, Number(v.z()));
    }
  }
}

}  // namespace

std::string DxfText(const std::vector<Part>& parts, const std::string& layer) {
  std::string out;
  DxfHeader(&out);
  for (const Part& part : parts) {
    if (part.as_3dface)
      Faces3d(&out, part.mesh, layer);
    else
      Polyface(&out, part.mesh, layer);
  }
  DxfFooter(&out);
  return out;
}

void WriteText(const std::string& path, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error(path, 0, "cannot write");
}

}  // namespace crashreel::assetgen
