#include "io/geometry.hpp"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "io/internal/dxf_scan.hpp"
#include "io/internal/polygon.hpp"
#include "io/vtp.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

constexpr std::string_view kBinaryDxfSentinel = "AutoCAD Binary DXF";
// The root node assimp's DXF importer creates; it carries assimp's z-up to y-up rotation.
constexpr std::string_view kDxfRootName = "<DXF_ROOT>";
// assimp DXF messages that the scan reports more precisely (with counts and names).
constexpr std::string_view kCoveredByScan[] = {
    "DXF: BLOCK rotation not currently implemented",
    "DXF: INSERT within a BLOCK not currently supported; skipping",
};

// Collects assimp's warnings and errors. assimp has one global logger: it is installed once
// (DefaultLogger::set takes ownership; never removed) and hands each message to the vector of
// the load running on the thread that logged it, so that loads may run side by side (each with
// its own Importer, which assimp supports).
thread_local std::vector<std::string>* t_assimp_messages = nullptr;

class LogBridge final : public Assimp::Logger {
 public:
  LogBridge() : Logger(Logger::NORMAL) {}
  bool attachStream(Assimp::LogStream*, unsigned int) override { return false; }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 private:
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnWarn(const char* message) override { Keep(message); }
  void OnError(const char* message) override { Keep(message); }
  static void Keep(const char* message) {
    if (t_assimp_messages) t_assimp_messages->emplace_back(message);
  }
};

// This thread's assimp messages go to `messages` while it lives.
class ScopedLogBridge {
 public:
  explicit ScopedLogBridge(std::vector<std::string>* messages) {
    static std::once_flag installed;
    std::call_once(installed, [] { Assimp::DefaultLogger::set(new LogBridge()); });
    t_assimp_messages = messages;
  }
  ~ScopedLogBridge() { t_assimp_messages = nullptr; }
  ScopedLogBridge(const ScopedLogBridge&) = delete;
  ScopedLogBridge& operator=(const ScopedLogBridge&) = delete;
};

std::string ReadAll(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(name, 0, "cannot open: is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(name, 0, std::string("cannot open: ") + (errno ? std::strerror(errno) : "failed"));
  }
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error(name, 0, "cannot read: " + std::string(std::strerror(errno)));
  return text;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string FormatName(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return ext;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d x;
  x << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return x;
}

// Welds exactly equal positions (-0 and +0 are one position).
class Welder {
 public:
  std::uint32_t Add(const Eigen::Vector3f& p) {
    const Key key{std::bit_cast<std::uint32_t>(p.x() + 0.0f),
                  std::bit_cast<std::uint32_t>(p.y() + 0.0f),
                  std::bit_cast<std::uint32_t>(p.z() + 0.0f)};
    const auto [it, added] = index_.try_emplace(key, static_cast<std::uint32_t>(positions.size()));
    if (added) positions.push_back(p);
    return it->second;
  }

  std::vector<Eigen::Vector3f> positions;

 private:
  using Key = std::array<std::uint32_t, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return std::hash<std::uint64_t>()((std::uint64_t{k[0]} << 32 | k[1]) ^
                                        (std::uint64_t{k[2]} * 0x9E3779B97F4A7C15ull));
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

// Edges as unordered pairs, each once, in first-seen order.
class EdgeSet {
 public:
  void Add(std::uint32_t a, std::uint32_t b) {
    if (a == b) return;
    if (seen_.insert(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b)).second) {
      edges.push_back({a, b});
    }
  }
  std::vector<std::array<std::uint32_t, 2>> edges;

 private:
  std::unordered_set<std::uint64_t> seen_;
};

class MeshBuilder {
 public:
  MeshBuilder(const std::string& name, double metres_per_unit)
      : name_(name), metres_per_unit_(metres_per_unit) {}

  // X_FileNode maps the node's coordinates to the file's frame (file units).
  void AddMesh(const aiMesh& mesh, const Eigen::Matrix4d& X_FileNode, LoadedGeometry& out) {
    constexpr std::uint32_t kUnset = ~std::uint32_t{0};
    std::vector<std::uint32_t> welded(mesh.mNumVertices, kUnset);
    auto vertex = [&](unsigned int i) {
      if (i >= mesh.mNumVertices || !mesh.mVertices) {
        throw Error(name_, 0, "corrupt mesh: vertex index out of range");
      }
      if (welded[i] == kUnset) {
        const aiVector3D& v = mesh.mVertices[i];
        welded[i] = Add(X_FileNode.topLeftCorner<3, 3>() * Eigen::Vector3d(v.x, v.y, v.z) +
                        X_FileNode.topRightCorner<3, 1>());
      }
      return welded[i];
    };
    std::vector<std::uint32_t> corners;
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 1) ++points_;
      if (face.mNumIndices == 2) {
        edges_.Add(vertex(face.mIndices[0]), vertex(face.mIndices[1]));
        ++out.lines;
      }
      if (face.mNumIndices < 3) continue;
      corners.clear();
      for (unsigned int k = 0; k < face.mNumIndices; ++k) {
        const std::uint32_t c = vertex(face.mIndices[k]);
        if (corners.empty() || corners.back() != c) corners.push_back(c);
      }
      while (corners.size() > 1 && corners.back() == corners.front()) corners.pop_back();
      AddPolygon(corners, out);
    }
  }

  void Finish(LoadedGeometry& out) {
    out.mesh.positions = std::move(welder_.positions);
    out.mesh.edges = std::move(edges_.edges);
    const std::string format = out.format.empty() ? std::string() : out.format + ": ";
    if (points_) {
      out.warnings.push_back(name_ + ": " + format + std::to_string(points_) +
                             " point primitives ignored");
    }
    if (degenerate_) {
      out.warnings.push_back(name_ + ": " + format + std::to_string(degenerate_) +
                             " degenerate faces (fewer than 3 distinct corners) kept as edges or "
                             "dropped");
    }
  }

  std::size_t points() const { return points_; }

 private:
  std::uint32_t Add(const Eigen::Vector3d& p_file) {
    if (!p_file.allFinite()) throw Error(name_, 0, "corrupt mesh: non-finite coordinate");
    return welder_.Add((p_file * metres_per_unit_).cast<float>());
  }

  void AddPolygon(const std::vector<std::uint32_t>& corners, LoadedGeometry& out) {
    if (corners.size() < 3) {
      ++degenerate_;
      if (corners.size() == 2) edges_.Add(corners[0], corners[1]);
      return;
    }
    ++out.polygons;
    std::vector<Eigen::Vector3d> p;
    p.reserve(corners.size());
    for (auto c : corners) p.push_back(welder_.positions[c].cast<double>());
    for (const auto& t : internal::TriangulatePolygon(p)) {
      out.mesh.triangles.push_back({corners[t[0]], corners[t[1]], corners[t[2]]});
    }
    for (std::size_t k = 0; k < corners.size(); ++k) {
      edges_.Add(corners[k], corners[(k + 1) % corners.size()]);
    }
  }

  const std::string& name_;
  double metres_per_unit_;
  Welder welder_;
  EdgeSet edges_;
  std::size_t points_ = 0;
  std::size_t degenerate_ = 0;
};

void AddNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_FileNode,
             MeshBuilder& builder, LoadedGeometry& out) {
  for (unsigned int i = 0; i < node.mNumMeshes; ++i) {
    if (node.mMeshes[i] < scene.mNumMeshes && scene.mMeshes[node.mMeshes[i]]) {
      builder.AddMesh(*scene.mMeshes[node.mMeshes[i]], X_FileNode, out);
    }
  }
  for (unsigned int i = 0; i < node.mNumChildren; ++i) {
    if (const aiNode* child = node.mChildren[i]) {
      AddNode(scene, *child, X_FileNode * ToEigen(child->mTransformation), builder, out);
    }
  }
}

// assimp's messages, each once (with a count when repeated), minus those the scan covers.
void AddAssimpMessages(const std::vector<std::string>& messages, bool dxf, const std::string& name,
                       std::vector<std::string>& warnings) {
  std::vector<std::pair<std::string, std::size_t>> unique;
  for (const auto& m : messages) {
    if (dxf && std::find(std::begin(kCoveredByScan), std::end(kCoveredByScan), m) !=
                   std::end(kCoveredByScan)) {
      continue;
    }
    auto it =
        std::find_if(unique.begin(), unique.end(), [&](const auto& u) { return u.first == m; });
    if (it == unique.end()) {
      unique.emplace_back(m, 1);
    } else {
      ++it->second;
    }
  }
  for (const auto& [m, n] : unique) {
    warnings.push_back(name + ": " + m + (n > 1 ? " (" + std::to_string(n) + " times)" : ""));
  }
}

void MarkZeroArea(LoadedGeometry& out) {
  if (out.polygons > 0) {
    // Zero area within float precision: the sine of every corner angle below 1e-6.
    bool any_area = false;
    for (const auto& t : out.mesh.triangles) {
      const Eigen::Vector3d a = out.mesh.positions[t[0]].cast<double>();
      const Eigen::Vector3d e1 = out.mesh.positions[t[1]].cast<double>() - a;
      const Eigen::Vector3d e2 = out.mesh.positions[t[2]].cast<double>() - a;
      if (e1.cross(e2).norm() > 1e-6 * e1.norm() * e2.norm()) {
        any_area = true;
        break;
      }
    }
    out.zero_area = !any_area;
  }
}

}  // namespace

LoadedGeometry LoadGeometry(const std::filesystem::path& path, double metres_per_unit) {
  const std::string name = path.string();
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit)) {
    throw Error(
        name, 0,
        "metres per unit must be a positive number, not " + std::to_string(metres_per_unit));
  }
  const std::string text = ReadAll(path, name);
  if (text.empty()) throw Error(name, 0, "empty file");
  // VTK XML PolyData (OpenSim's meshes) is read here, not by assimp (which has no reader for it).
  if (Lower(path.extension().string()) == ".vtp") {
    LoadedGeometry out = VtpGeometry(ParseVtp(text, name), name, metres_per_unit);
    MarkZeroArea(out);
    if (out.mesh.Empty())
      throw Error(name, 0,
                  "nothing drawable: " + std::to_string(out.mesh.positions.size()) +
                      " points but no polygons, strips or lines");
    return out;
  }
  if (std::string_view(text).starts_with(kBinaryDxfSentinel)) {
    throw Error(name, 0,
                "binary DXF is not supported (assimp reads ASCII DXF only); save as ASCII");
  }
  const bool dxf_name = Lower(path.extension().string()) == ".dxf";
  std::optional<internal::DxfScan> scan;
  auto dxf_scan = [&]() -> const internal::DxfScan& {
    if (!scan) scan = internal::ScanDxf(text);
    return *scan;
  };
  std::string doubled;
  std::string_view dxf_text = text;
  if (dxf_name) {
    if (!dxf_scan().has_section) throw Error(name, 0, "not an ASCII DXF file (no SECTION)");
    if (!dxf_scan().doubled_vertices.empty()) {
      doubled = internal::DoublePolylineVertices(text, dxf_scan());
      dxf_text = doubled;
    }
  }

  LoadedGeometry out;
  out.format = FormatName(path);
  std::vector<std::string> messages;
  MeshBuilder builder(name, metres_per_unit);
  bool dxf = false;
  {
    const ScopedLogBridge bridge(&messages);
    Assimp::Importer importer;
    // Keep Collada's geometry as authored too (assimp would rotate it to y-up).
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    // No post-processing: assimp's triangulation would lose the polygon outlines, and its axis
    // and unit conversions would leave the file's frame. A DXF goes in with its polyline vertices
    // doubled so that assimp keeps every segment; it refers to no other file, so reading it from
    // memory loses nothing.
    const aiScene* scene =
        dxf_name ? importer.ReadFileFromMemory(dxf_text.data(), dxf_text.size(), 0, "dxf")
                 : importer.ReadFile(name, 0);
    if (!scene || !scene->mRootNode) {
      const std::string error = importer.GetErrorString();
      if (error == "DXF: this file contains no 3d data") {
        const std::string dropped = internal::DroppedSummary(dxf_scan());
        throw Error(name, 0, "nothing drawable: " + (dropped.empty() ? error : dropped));
      }
      throw Error(name, 0, error.empty() ? "assimp could not read the file" : error);
    }
    dxf = std::string_view(scene->mRootNode->mName.C_Str()) == kDxfRootName;
    if (dxf) out.format = "DXF";
    // A DXF has no node transforms of its own: the root's is assimp's rotation, left out.
    const Eigen::Matrix4d X_FileRoot =
        dxf ? Eigen::Matrix4d::Identity() : ToEigen(scene->mRootNode->mTransformation);
    AddNode(*scene, *scene->mRootNode, X_FileRoot, builder, out);
  }

  if (dxf) {
    const auto& s = dxf_scan();
    if (const std::string dropped = internal::DroppedSummary(s); !dropped.empty()) {
      out.warnings.push_back(name + ": " + dropped);
    }
    for (const auto& note : s.notes) out.warnings.push_back(name + ": " + note);
  }
  AddAssimpMessages(messages, dxf, name, out.warnings);
  builder.Finish(out);
  MarkZeroArea(out);
  if (out.mesh.Empty()) {
    std::string what = dxf ? internal::DroppedSummary(dxf_scan()) : std::string();
    if (what.empty()) {
      what = builder.points() ? std::to_string(builder.points()) + " points but no faces or lines"
                              : "no faces or lines";
    }
    throw Error(name, 0, "nothing drawable: " + what);
  }
  return out;
}

}  // namespace crashreel
