#include "render/shading.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::render {
namespace {

constexpr std::uint32_t kNone = ~std::uint32_t{0};

// -0 and +0 as one value, for welding.
std::uint32_t WeldBits(float f) { return std::bit_cast<std::uint32_t>(f + 0.0f); }

// An open-addressing table of distinct keys (linear probing, at most half full): the welding of
// positions and the sets of edges, a few times faster than the node-based standard containers
// for a 100,000-triangle mesh (PrepareShading of Job A's 13 meshes: 68.8 -> 20.4 ms).
template <typename Key, typename Hash>
class FlatIndex {
 public:
  explicit FlatIndex(std::size_t expected) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    keys_.resize(capacity);
    values_.assign(capacity, kNone);
    mask_ = capacity - 1;
  }
  // The value stored for `key`, storing `value` if the key is new.
  std::uint32_t Insert(const Key& key, std::uint32_t value) {
    for (std::size_t i = Hash{}(key)&mask_;; i = (i + 1) & mask_) {
      if (values_[i] == kNone) {
        keys_[i] = key;
        values_[i] = value;
        return value;
      }
      if (keys_[i] == key) return values_[i];
    }
  }
  // Whether `key` was new (then stored).
  bool Add(const Key& key) {
    for (std::size_t i = Hash{}(key)&mask_;; i = (i + 1) & mask_) {
      if (values_[i] == kNone) {
        keys_[i] = key;
        values_[i] = 0;
        return true;
      }
      if (keys_[i] == key) return false;
    }
  }
  bool Contains(const Key& key) const {
    for (std::size_t i = Hash{}(key)&mask_;; i = (i + 1) & mask_) {
      if (values_[i] == kNone) return false;
      if (keys_[i] == key) return true;
    }
  }

 private:
  std::vector<Key> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
};

struct Mix64 {
  std::size_t operator()(std::uint64_t k) const {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
};
struct PositionHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
    return Mix64{}((std::uint64_t{k[0]} << 32 | k[1]) ^
                   (std::uint64_t{k[2]} * 0x9E3779B97F4A7C15ull));
  }
};

// Welds vertices at exactly equal positions, so that faces authored without shared vertices
// (DXF 3DFACE) still smooth and share edges: each vertex maps to the first at its position.
std::vector<std::uint32_t> WeldMap(const Mesh& mesh) {
  FlatIndex<std::array<std::uint32_t, 3>, PositionHash> first(mesh.positions.size());
  std::vector<std::uint32_t> weld(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    weld[i] = first.Insert({WeldBits(p.x()), WeldBits(p.y()), WeldBits(p.z())},
                           static_cast<std::uint32_t>(i));
  }
  return weld;
}

std::uint32_t Find(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Closed and consistently wound: every directed edge a->b of the triangles (welded corners)
// occurs once and its reverse b->a once. Then the sign of each connected piece's volume says
// which way its faces point; pieces wound differently (or of no volume) leave the mesh kOpen.
Closure FindClosure(const Mesh& mesh, const std::vector<std::uint32_t>& weld) {
  // Each directed edge as its undirected key (lower point, higher point) and its direction in
  // the lowest bit, sorted once: a closed, consistent mesh has every undirected key exactly
  // twice, once each way.
  const std::uint64_t n = mesh.positions.size();
  CRASHREEL_ASSERT(n < (std::uint64_t{1} << 31));  // n * n * 2 fits 64 bits
  std::vector<std::uint64_t> directed;
  directed.reserve(mesh.triangles.size() * 3);
  std::vector<std::uint32_t> parent(n);
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  for (const auto& t : mesh.triangles) {
    const std::uint32_t a = weld[t[0]], b = weld[t[1]], c = weld[t[2]];
    if (a == b || b == c || c == a) continue;  // a sliver of repeated corners closes nothing
    for (auto [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const std::uint64_t lo = std::min(u, v), hi = std::max(u, v);
      directed.push_back((lo * n + hi) << 1 | (u < v ? 0u : 1u));
    }
    parent[Find(parent, a)] = Find(parent, b);
    parent[Find(parent, b)] = Find(parent, c);
  }
  if (directed.empty()) return Closure::kOpen;
  std::sort(directed.begin(), directed.end());
  if (directed.size() % 2 != 0) return Closure::kOpen;
  for (std::size_t i = 0; i < directed.size(); i += 2) {
    // The pair: one key, both directions (0 sorts first); the next pair a different key.
    if (directed[i] >> 1 != directed[i + 1] >> 1 || (directed[i] & 1) != 0 ||
        (directed[i + 1] & 1) != 1)
      return Closure::kOpen;
  }

  // Six times the signed volume of each piece: the sum of a . (b x c) over its triangles.
  std::vector<double> volume(n, 0.0);
  std::vector<std::uint32_t> pieces;
  std::vector<char> is_piece(n, 0);
  for (const auto& t : mesh.triangles) {
    const std::uint32_t a = weld[t[0]], b = weld[t[1]], c = weld[t[2]];
    if (a == b || b == c || c == a) continue;
    const Eigen::Vector3d pa = mesh.positions[a].cast<double>(),
                          pb = mesh.positions[b].cast<double>(),
                          pc = mesh.positions[c].cast<double>();
    const std::uint32_t root = Find(parent, a);
    if (!is_piece[root]) is_piece[root] = 1, pieces.push_back(root);
    volume[root] += pa.dot(pb.cross(pc));
  }
  int sign = 0;
  for (const std::uint32_t piece : pieces) {
    const double v = volume[piece];
    const int s = v > 0 ? 1 : v < 0 ? -1 : 0;
    if (s == 0 || (sign != 0 && s != sign)) return Closure::kOpen;
    sign = s;
  }
  return sign > 0 ? Closure::kOutward : Closure::kInward;
}

}  // namespace

ShadingMesh PrepareShading(const Mesh& mesh, double crease_deg) {
  const std::vector<std::uint32_t> weld = WeldMap(mesh);
  const std::size_t nt = mesh.triangles.size();
  const std::size_t np = mesh.positions.size();

  // Face normals by winding, area-weighted (unnormalised cross product), and unit versions;
  // the faces at each welded point, in face order (offsets into one array).
  std::vector<Eigen::Vector3f> area_normal(nt), unit_normal(nt);
  std::vector<std::uint32_t> first_face(np + 1, 0);
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& t = mesh.triangles[f];
    const Eigen::Vector3f& a = mesh.positions[t[0]];
    area_normal[f] = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    const float len = area_normal[f].norm();
    unit_normal[f] = len > 0 ? Eigen::Vector3f(area_normal[f] / len) : Eigen::Vector3f::Zero();
    for (auto i : t) ++first_face[weld[i] + 1];
  }
  for (std::size_t p = 0; p < np; ++p) first_face[p + 1] += first_face[p];
  std::vector<std::uint32_t> faces_at(first_face[np]);
  {
    std::vector<std::uint32_t> fill(first_face.begin(), first_face.end() - 1);
    for (std::size_t f = 0; f < nt; ++f)
      for (auto i : mesh.triangles[f]) faces_at[fill[weld[i]]++] = static_cast<std::uint32_t>(f);
  }

  const float cos_crease = static_cast<float>(std::cos(crease_deg * kDegToRad));
  ShadingMesh out;
  out.triangle_indices.reserve(nt * 3);
  // The vertices made so far at each welded point, as a chain: one vertex per (point, normal),
  // normals compared bit for bit.
  std::vector<std::uint32_t> first_vertex(np, kNone), next_vertex;
  for (std::size_t f = 0; f < nt; ++f) {
    if (unit_normal[f].squaredNorm() == 0) continue;  // zero area: nothing to draw or light
    for (auto i : mesh.triangles[f]) {
      const std::uint32_t w = weld[i];
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t k = first_face[w]; k < first_face[w + 1]; ++k) {
        const std::uint32_t g = faces_at[k];
        // Neighbours may be wound the other way: compare and add them with their sign aligned
        // to this face, so a flipped neighbour smooths like a consistent one.
        const float c = unit_normal[g].dot(unit_normal[f]);
        if (std::abs(c) >= cos_crease) sum += (c < 0 ? -1.0f : 1.0f) * area_normal[g];
      }
      if (sum.squaredNorm() == 0) sum = unit_normal[f];
      const Eigen::Vector3f n = sum.squaredNorm() > 0 ? sum.normalized() : Eigen::Vector3f::UnitZ();
      const std::array<float, 3> normal = {n.x(), n.y(), n.z()};
      std::uint32_t v = first_vertex[w];
      while (v != kNone &&
             std::memcmp(out.vertices[v].normal.data(), normal.data(), sizeof normal) != 0)
        v = next_vertex[v];
      if (v == kNone) {
        v = static_cast<std::uint32_t>(out.vertices.size());
        const Eigen::Vector3f& p = mesh.positions[w];
        out.vertices.push_back({{p.x(), p.y(), p.z()}, normal});
        next_vertex.push_back(first_vertex[w]);
        first_vertex[w] = v;
      }
      out.triangle_indices.push_back(v);
    }
  }

  // Edges between welded points; an edge that no triangle has is a free line.
  const auto key = [&](std::uint32_t a, std::uint32_t b) {
    a = weld[a], b = weld[b];
    return a < b ? std::uint64_t{a} << 32 | b : std::uint64_t{b} << 32 | a;
  };
  if (!mesh.edges.empty()) {
    FlatIndex<std::uint64_t, Mix64> triangle_edges(3 * nt);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) triangle_edges.Add(key(t[k], t[(k + 1) % 3]));
    std::vector<std::uint32_t> point_of(np, kNone);
    const auto point = [&](std::uint32_t i) {
      std::uint32_t& p = point_of[weld[i]];
      if (p == kNone) {
        p = static_cast<std::uint32_t>(out.points.size());
        const auto& q = mesh.positions[weld[i]];
        out.points.push_back({q.x(), q.y(), q.z()});
      }
      return p;
    };
    FlatIndex<std::uint64_t, Mix64> seen(mesh.edges.size());
    for (const auto& e : mesh.edges) {
      const std::uint64_t k = key(e[0], e[1]);
      if (k >> 32 == (k & 0xFFFFFFFFu) || !seen.Add(k)) continue;
      auto& target = triangle_edges.Contains(k) ? out.edge_indices : out.line_indices;
      target.push_back(point(e[0]));
      target.push_back(point(e[1]));
    }
  }
  out.closure = FindClosure(mesh, weld);
  return out;
}

}  // namespace crashreel::render
