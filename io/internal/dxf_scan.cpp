#include "io/internal/dxf_scan.hpp"

#include <array>
#include <charconv>
#include <set>

namespace crashreel::internal {
namespace {

struct Pair {
  int code = -1;
  std::string value;
  std::size_t begin = 0;  // offset of the group code's line in the text
};

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

// Group code / value pairs, lines trimmed like assimp's LineReader does.
std::vector<Pair> ReadPairs(std::string_view text) {
  std::vector<Pair> pairs;
  std::size_t pos = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    return true;
  };
  std::string_view code, value;
  for (std::size_t begin = 0; next_line(code) && next_line(value); begin = pos) {
    Pair pair;
    if (std::from_chars(code.data(), code.data() + code.size(), pair.code).ec != std::errc{}) {
      pair.code = -1;
    }
    pair.value = value;
    pair.begin = begin;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

double AsDouble(const std::string& value) {
  double v = 0;
  std::from_chars(value.data(), value.data() + value.size(), v);
  return v;
}

int AsInt(const std::string& value) {
  int v = 0;
  std::from_chars(value.data(), value.data() + value.size(), v);
  return v;
}

struct Entity {
  std::string type;
  std::vector<Pair> pairs;
  std::size_t begin = 0, end = 0;  // byte range in the text

  const Pair* Find(int code) const {
    for (const auto& p : pairs)
      if (p.code == code) return &p;
    return nullptr;
  }
  bool Has(int code) const { return Find(code) != nullptr; }
  int Int(int code) const { return Has(code) ? AsInt(Find(code)->value) : 0; }
  double Double(int code) const { return Has(code) ? AsDouble(Find(code)->value) : 0.0; }
};

bool ReadByAssimp(const std::string& type) {
  return type == "POLYLINE" || type == "3DFACE" || type == "LINE" || type == "3DLINE";
}

// Structure or children handled with their parent, never counted as dropped drawables.
bool NotADrawable(const std::string& type) {
  return type == "VERTEX" || type == "SEQEND" || type == "VIEWPORT";
}

struct Block {
  std::map<std::string, std::size_t> dropped;
  bool nested_insert = false;
  std::size_t after_nested = 0;         // entities assimp skips after a nested INSERT
  std::array<double, 3> base{};         // the BLOCK's base point (groups 10/20/30)
  std::array<double, 3> assimp_base{};  // what assimp ends up with, see Process()
  std::string shifted_by;               // the dropped entity that moved assimp_base last
  std::string renamed_to;               // a dropped entity's group 2 that assimp takes as the name
};

std::string Plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

class Scanner {
 public:
  DxfScan Run(std::string_view text) {
    Entity entity;
    bool eof = false;
    for (auto& pair : ReadPairs(text)) {
      if (pair.code == 0) {
        entity.end = pair.begin;
        if (!entity.type.empty() && !Process(entity)) {
          eof = true;
          break;
        }
        entity = Entity{std::move(pair.value), {}, pair.begin, pair.begin};
      } else if (!entity.type.empty()) {
        entity.pairs.push_back(std::move(pair));
      }
    }
    entity.end = text.size();
    if (!eof && !entity.type.empty()) Process(entity);
    EndPolyline();
    Summarise();
    return std::move(scan_);
  }

 private:
  enum class Section { kNone, kBlocks, kEntities, kOther };

  // Returns false at EOF.
  bool Process(const Entity& e) {
    if (e.type == "EOF") return false;
    if (e.type == "SECTION") {
      scan_.has_section = true;
      const Pair* name = e.Find(2);
      section_ = !name                       ? Section::kOther
                 : name->value == "ENTITIES" ? Section::kEntities
                 : name->value == "BLOCKS"   ? Section::kBlocks
                                             : Section::kOther;
      return true;
    }
    if (e.type == "ENDSEC") {
      EndPolyline();
      section_ = Section::kNone;
      block_ = nullptr;
      return true;
    }
    if (section_ == Section::kBlocks && e.type == "BLOCK") {
      const Pair* name = e.Find(2);
      block_ = &blocks_[name ? name->value : std::string()];
      block_->base = {e.Double(10), e.Double(20), e.Double(30)};
      block_->assimp_base = block_->base;
      return true;
    }
    if (section_ == Section::kBlocks && e.type == "ENDBLK") {
      EndPolyline();
      block_ = nullptr;
      return true;
    }
    const bool in_entities = section_ == Section::kEntities;
    if (!in_entities && !block_) return true;

    if (in_polyline_) {
      if (e.type == "VERTEX") {
        Vertex(e);
        return true;
      }
      EndPolyline();
      if (e.type == "SEQEND") return true;
    }
    if (block_ && block_->nested_insert) {
      if (!NotADrawable(e.type)) ++block_->after_nested;
      return true;
    }
    if (e.type == "POLYLINE") {
      in_polyline_ = true;
      polyline_flags_ = e.Int(70);
      vertices_.clear();
      return true;
    }
    if (e.type == "INSERT") {
      if (in_entities) {
        if (const Pair* name = e.Find(2)) inserted_.insert(name->value);
        if (e.Double(50) != 0) ++rotated_inserts_;
        if (e.Int(70) > 1 || e.Int(71) > 1) ++array_inserts_;
      } else {
        block_->nested_insert = true;
      }
      return true;
    }
    if (ReadByAssimp(e.type) || NotADrawable(e.type)) return true;

    auto& dropped = in_entities ? scan_.dropped : block_->dropped;
    ++dropped[e.type];
    if (block_) {
      // assimp's BLOCK parser reads group codes 2 and 10/20/30 of every entity it skips as
      // the block's own name and base point.
      for (const auto& p : e.pairs) {
        if (p.code != 10 && p.code != 20 && p.code != 30) continue;
        block_->assimp_base[static_cast<std::size_t>(p.code / 10 - 1)] = AsDouble(p.value);
        if (block_->assimp_base != block_->base) block_->shifted_by = e.type;
      }
      if (const Pair* name = e.Find(2)) block_->renamed_to = name->value;
    }
    return true;
  }

  void Vertex(const Entity& e) {
    if (polyline_flags_ & 64) {  // polyface mesh: faces carry one-based indices in 71-74
      bool negative = false;
      for (int code = 71; code <= 74; ++code) {
        if (const Pair* p = e.Find(code); p && !p->value.empty() && p->value[0] == '-') {
          negative = true;
        }
      }
      if (negative) ++negative_faces_;
      return;
    }
    vertices_.emplace_back(e.begin, e.end);
    if (e.Double(42) != 0) ++bulges_;
  }

  void EndPolyline() {
    if (!in_polyline_) return;
    in_polyline_ = false;
    if (polyline_flags_ & 64) return;
    if (polyline_flags_ & 16) {
      ++polygon_meshes_;
      return;
    }
    // Vertices 0, 1, 1, 2, 2, ..., n-1 make assimp's pairs every segment (the closing one it
    // adds from the last and first vertex).
    for (std::size_t i = 1; i + 1 < vertices_.size(); ++i) {
      scan_.doubled_vertices.push_back(vertices_[i]);
    }
  }

  void Summarise() {
    auto& notes = scan_.notes;
    for (const auto& name : inserted_) {
      const auto it = blocks_.find(name);
      if (it == blocks_.end()) continue;
      const Block& b = it->second;
      const std::string where = "DXF: block \"" + name + "\": ";
      for (const auto& [type, n] : b.dropped) scan_.dropped[type] += n;
      if (b.nested_insert) {
        notes.push_back(where + "an INSERT inside a BLOCK is dropped together with the " +
                        Plural(b.after_nested, "entity", "entities") +
                        " after it (assimp does not import nested blocks)");
      }
      if (b.assimp_base != b.base) {
        notes.push_back(where + "assimp takes the position of a dropped " + b.shifted_by +
                        " as the block's base point, so the block is drawn shifted");
      }
      if (!b.renamed_to.empty()) {
        notes.push_back(where + "assimp takes group 2 of a dropped entity (\"" + b.renamed_to +
                        "\") as the block's name, so INSERTs of it may not resolve");
      }
    }
    if (rotated_inserts_) {
      notes.push_back(
          "DXF: " + Plural(rotated_inserts_, "INSERT entity has", "INSERT entities have") +
          " a rotation (group 50) that assimp ignores; drawn unrotated");
    }
    if (array_inserts_) {
      notes.push_back("DXF: " + Plural(array_inserts_, "INSERT entity is", "INSERT entities are") +
                      " an array (groups 70/71) that assimp places once");
    }
    if (negative_faces_) {
      notes.push_back(
          "DXF: " + Plural(negative_faces_, "polyface mesh face has", "polyface mesh faces have") +
          " negative vertex indices (invisible edges); assimp drops those corners");
    }
    if (bulges_) {
      notes.push_back("DXF: " + Plural(bulges_, "polyline vertex has", "polyline vertices have") +
                      " a bulge (arc segment, group 42); drawn straight");
    }
    if (polygon_meshes_) {
      notes.push_back(
          "DXF: " + Plural(polygon_meshes_, "POLYLINE polygon mesh", "POLYLINE polygon meshes") +
          " (flag 16) imported as loose segments (assimp reads only polyface meshes as faces)");
    }
  }

  DxfScan scan_;
  Section section_ = Section::kNone;
  std::map<std::string, Block> blocks_;
  Block* block_ = nullptr;
  std::set<std::string> inserted_;
  bool in_polyline_ = false;
  int polyline_flags_ = 0;
  std::vector<std::pair<std::size_t, std::size_t>> vertices_;  // byte ranges
  std::size_t rotated_inserts_ = 0, array_inserts_ = 0, negative_faces_ = 0, bulges_ = 0,
              polygon_meshes_ = 0;
};

}  // namespace

DxfScan ScanDxf(std::string_view text) { return Scanner().Run(text); }

std::string DoublePolylineVertices(std::string_view text, const DxfScan& scan) {
  std::string out;
  out.reserve(text.size() + text.size() / 4);
  std::size_t copied = 0;
  for (const auto& [begin, end] : scan.doubled_vertices) {
    out.append(text.substr(copied, end - copied));
    out.append(text.substr(begin, end - begin));
    copied = end;
  }
  out.append(text.substr(copied));
  return out;
}

std::string DroppedSummary(const DxfScan& scan) {
  std::string list;
  std::size_t total = 0;
  for (const auto& [type, n] : scan.dropped) {
    list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + type;
    total += n;
  }
  if (total == 0) return {};
  return "DXF: " + list + (total == 1 ? " entity" : " entities") +
         " dropped (assimp does not import them)";
}

}  // namespace crashreel::internal
