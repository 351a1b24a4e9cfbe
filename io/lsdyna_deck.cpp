#include "io/lsdyna_deck.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "io/lsdyna_ascii.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

std::string Upper(std::string_view s) {
  std::string u(s);
  for (char& c : u)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return u;
}

// Field widths of a card: integer fields and real fields.
struct Widths {
  int integer = 8, real = 16;
};

enum class Block { kNone, kTitle, kNode, kShell, kSolid, kPart, kRigid, kMerge, kInclude, kSkip };

class Parser {
 public:
  Parser(KeywordDeck* deck, int depth) : deck_(deck), depth_(depth) {}

  void Parse(std::string_view text, const std::string& file) {
    file_ = file;
    file_index_ = static_cast<std::uint32_t>(deck_->files.size());
    deck_->files.push_back(file);
    bool seen_keyword = false;
    std::size_t start = 0;
    int line = 0;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      std::string_view l = text.substr(start, end - start);
      start = end + 1;
      ++line;
      line_ = line;
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      if (l.empty() || l[0] == '$') continue;
      if (l[0] == '*') {
        Finish();
        const std::string word = Upper(Trim(l.substr(1)));
        if (!seen_keyword && depth_ == 0 && word.rfind("KEYWORD", 0) != 0)
          Fail("a keyword deck starts with *KEYWORD, got '*" + word + "'");
        seen_keyword = true;
        if (Keyword(word)) return;  // *END
        continue;
      }
      if (depth_ == 0 && !seen_keyword)
        Fail("a keyword deck starts with *KEYWORD (this line comes before it)");
      Card(l);
    }
    Finish();
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const { throw Error(file_, line_, message); }

  // Returns true for *END.
  bool Keyword(std::string word) {
    widths_ = long_ ? Widths{20, 20} : Widths{};
    // Long ('+') and I10 ('%') formats, written after the name.
    std::string name = word.substr(0, word.find_first_of(" \t"));
    if (!name.empty() && name.back() == '+') {
      widths_ = {20, 20};
      name.pop_back();
    } else if (!name.empty() && name.back() == '%') {
      widths_.integer = std::max(widths_.integer, 10);
      name.pop_back();
    } else if (word.find(" +") != std::string::npos || word.find("\t+") != std::string::npos) {
      widths_ = {20, 20};
    } else if (word.find(" %") != std::string::npos) {
      widths_.integer = std::max(widths_.integer, 10);
    }
    pending_title_ = false;
    part_heading_.reset();
    solid_header_.reset();
    rigid_done_ = false;
    if (name == "KEYWORD") {
      const std::string rest = word.substr(name.size());
      if (rest.find("LONG=Y") != std::string::npos || rest.find("LONG=S") != std::string::npos) {
        long_ = true;
        widths_ = {20, 20};
      }
      block_ = Block::kNone;
    } else if (name == "END") {
      return true;
    } else if (name == "TITLE") {
      block_ = Block::kTitle;
    } else if (name == "NODE") {
      block_ = Block::kNode;
    } else if (name == "ELEMENT_SHELL") {
      block_ = Block::kShell;
    } else if (name == "ELEMENT_SOLID") {
      block_ = Block::kSolid;
    } else if (name == "PART") {
      block_ = Block::kPart;
    } else if (name == "MAT_RIGID" || name == "MAT_020" || name == "MAT_RIGID_TITLE" ||
               name == "MAT_020_TITLE") {
      block_ = Block::kRigid;
      pending_title_ = name.size() > 6 && name.substr(name.size() - 6) == "_TITLE";
    } else if (name == "CONSTRAINED_RIGID_BODIES") {
      block_ = Block::kMerge;
    } else if (name == "INCLUDE") {
      block_ = Block::kInclude;
    } else {
      block_ = Block::kSkip;
      ++skipped_["*" + name];
    }
    block_line_ = line_;
    return false;
  }

  // The fields of a card: between commas (free format) or of the given widths.
  std::vector<std::string_view> Fields(std::string_view l, std::initializer_list<int> widths) {
    std::vector<std::string_view> f;
    if (l.find(',') != std::string_view::npos) {
      for (std::string_view s : Split(l, ',')) f.push_back(Trim(s));
      return f;
    }
    std::size_t at = 0;
    for (int w : widths) {
      if (at >= l.size()) {
        f.push_back({});
        continue;
      }
      f.push_back(Trim(l.substr(at, static_cast<std::size_t>(w))));
      at += static_cast<std::size_t>(w);
    }
    return f;
  }

  std::int64_t Integer(std::string_view s, const char* what) const {
    if (s.empty()) return 0;
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) {
      // "12." and "1.2e3" are integers written as reals by some writers.
      const std::optional<double> d = ParseFortranReal(s);
      // The range first: converting a double outside int64's range (or NaN) is undefined.
      if (d && std::abs(*d) < 9e15 && *d == std::trunc(*d)) return static_cast<std::int64_t>(*d);
      Fail(std::string(what) + " must be an integer, got '" + std::string(s) + "'");
    }
    return v;
  }

  double Real(std::string_view s, const char* what) const {
    if (s.empty()) return 0;
    const std::optional<double> d = ParseFortranReal(s);
    if (!d || !std::isfinite(*d))
      Fail(std::string(what) + " must be a number, got '" + std::string(s) + "'");
    return *d;
  }

  void Card(std::string_view l) {
    const int i = widths_.integer, r = widths_.real;
    switch (block_) {
      case Block::kNone:
        Fail("data outside any keyword: '" + std::string(Trim(l)) + "'");
      case Block::kSkip:
        return;
      case Block::kTitle:
        if (deck_->title.empty()) deck_->title = std::string(Trim(l));
        block_ = Block::kSkip;
        return;
      case Block::kNode: {
        const auto f = Fields(l, {i, r, r, r, i, i});
        DeckNode n;
        n.id = Integer(f[0], "*NODE: NID");
        if (n.id <= 0)
          Fail("*NODE: NID must be a positive integer, got '" + std::string(f[0]) + "'");
        for (int k = 0; k < 3; ++k)
          n.x[k] = Real(k + 1 < static_cast<int>(f.size()) ? f[static_cast<std::size_t>(k) + 1]
                                                           : std::string_view{},
                        k == 0   ? "*NODE: X"
                        : k == 1 ? "*NODE: Y"
                                 : "*NODE: Z");
        const auto [it, fresh] = deck_->node_index.emplace(n.id, deck_->nodes.size());
        if (!fresh) Fail("*NODE: node " + std::to_string(n.id) + " is defined twice");
        deck_->nodes.push_back(n);
        return;
      }
      case Block::kShell: {
        const auto f = Fields(l, {i, i, i, i, i, i, i, i, i, i});
        DeckElement e = Element(f, "*ELEMENT_SHELL");
        for (std::size_t k = 0; k < 4; ++k)
          e.nodes[k] = k + 2 < f.size() ? Integer(f[k + 2], "*ELEMENT_SHELL: node") : 0;
        if (e.nodes[0] == 0 || e.nodes[1] == 0 || e.nodes[2] == 0)
          Fail("*ELEMENT_SHELL: element " + std::to_string(e.id) +
               " needs at least three nodes (N1, N2, N3)");
        if (e.nodes[3] == 0) e.nodes[3] = e.nodes[2];
        deck_->shells.push_back(e);
        return;
      }
      case Block::kSolid: {
        const auto f = Fields(l, {i, i, i, i, i, i, i, i, i, i});
        if (solid_header_) {  // the node card of the two-card format
          DeckElement e = *solid_header_;
          solid_header_.reset();
          for (std::size_t k = 0; k < 8; ++k)
            e.nodes[k] = k < f.size() ? Integer(f[k], "*ELEMENT_SOLID: node") : 0;
          // N9 or N10 given: a 10-node tetrahedron, drawn by its corners N1..N4.
          if (f.size() > 8 && (!f[8].empty() || (f.size() > 9 && !f[9].empty())))
            for (std::size_t k = 4; k < 8; ++k) e.nodes[k] = e.nodes[3];
          AddSolid(e);
          return;
        }
        DeckElement e = Element(f, "*ELEMENT_SOLID");
        bool nodes = false;
        for (std::size_t k = 2; k < f.size(); ++k) nodes = nodes || !f[k].empty();
        if (!nodes) {  // EID PID alone: the nodes follow on the next card
          solid_header_ = e;
          return;
        }
        for (std::size_t k = 0; k < 8; ++k)
          e.nodes[k] = k + 2 < f.size() ? Integer(f[k + 2], "*ELEMENT_SOLID: node") : 0;
        AddSolid(e);
        return;
      }
      case Block::kPart: {
        if (!part_heading_) {
          part_heading_ = std::string(Trim(l));
          heading_line_ = line_;
          return;
        }
        const int w = widths_.integer == 20 ? 20 : 10;
        const auto f = Fields(l, {w, w, w, w, w, w, w, w});
        DeckPart p;
        p.id = Integer(f[0], "*PART: PID");
        if (p.id <= 0)
          Fail("*PART: PID must be a positive integer, got '" + std::string(f[0]) + "'");
        p.section = f.size() > 1 ? Integer(f[1], "*PART: SECID") : 0;
        p.material = f.size() > 2 ? Integer(f[2], "*PART: MID") : 0;
        p.title = *part_heading_;
        p.file = file_;
        p.line = line_;
        part_heading_.reset();
        for (const DeckPart& q : deck_->parts)
          if (q.id == p.id) Fail("*PART: part " + std::to_string(p.id) + " is defined twice");
        deck_->parts.push_back(p);
        return;
      }
      case Block::kRigid: {
        if (pending_title_) {
          pending_title_ = false;
          return;
        }
        if (rigid_done_) return;  // its later cards (constraints, inertia)
        const int w = widths_.integer == 20 ? 20 : 10;
        const auto f = Fields(l, {w});
        const std::int64_t mid = Integer(f[0], "*MAT_RIGID: MID");
        if (mid <= 0)
          Fail("*MAT_RIGID: MID must be a positive integer, got '" + std::string(f[0]) + "'");
        rigid_materials_->insert(mid);
        rigid_done_ = true;
        return;
      }
      case Block::kMerge: {
        const int w = widths_.integer == 20 ? 20 : 10;
        const auto f = Fields(l, {w, w, w});
        DeckMerge m;
        m.main = Integer(f[0], "*CONSTRAINED_RIGID_BODIES: PIDL");
        m.secondary = f.size() > 1 ? Integer(f[1], "*CONSTRAINED_RIGID_BODIES: PIDC") : 0;
        if (m.main <= 0 || m.secondary <= 0)
          Fail(
              "*CONSTRAINED_RIGID_BODIES: needs two part ids (the main rigid part, the one "
              "merged into it)");
        m.file = file_index_;
        m.line = line_;
        deck_->merged.push_back(m);
        return;
      }
      case Block::kInclude: {
        const std::string name(Trim(l));
        if (depth_ >= 16) Fail("*INCLUDE: more than 16 nested includes");
        const std::filesystem::path target =
            std::filesystem::path(file_).parent_path() / std::filesystem::path(name);
        const std::string text = ReadTextFile(target.string());
        Parser inner(deck_, depth_ + 1);
        inner.rigid_materials_ = rigid_materials_;
        inner.skipped_ = std::move(skipped_);
        inner.long_ = long_;
        inner.Parse(text, target.string());
        skipped_ = std::move(inner.skipped_);
        return;
      }
    }
  }

  DeckElement Element(const std::vector<std::string_view>& f, const char* what) {
    DeckElement e;
    e.id = Integer(f[0], what);
    if (e.id <= 0)
      Fail(std::string(what) + ": EID must be a positive integer, got '" + std::string(f[0]) + "'");
    e.part = f.size() > 1 ? Integer(f[1], what) : 0;
    if (e.part <= 0)
      Fail(std::string(what) + ": element " + std::to_string(e.id) + " names no part (PID)");
    e.file = file_index_;
    e.line = line_;
    return e;
  }

  void AddSolid(const DeckElement& e) {
    for (std::size_t k = 0; k < 4; ++k)
      if (e.nodes[k] == 0)
        Fail("*ELEMENT_SOLID: element " + std::to_string(e.id) + " needs nodes N1..N4");
    DeckElement s = e;
    // Blank N5..N8 (a tetrahedron written with four nodes) repeat N4.
    for (std::size_t k = 4; k < 8; ++k)
      if (s.nodes[k] == 0) s.nodes[k] = s.nodes[3];
    deck_->solids.push_back(s);
  }

  // End of a keyword's block: what it left unfinished.
  void Finish() {
    if (part_heading_) {
      line_ = heading_line_;
      Fail("*PART: the heading '" + *part_heading_ + "' has no card (PID, SECID, MID) after it");
    }
    if (solid_header_) {
      line_ = solid_header_->line;
      Fail("*ELEMENT_SOLID: element " + std::to_string(solid_header_->id) +
           " has no node card after it");
    }
    part_heading_.reset();
    solid_header_.reset();
  }

 public:
  std::set<std::int64_t>* rigid_materials_ = nullptr;
  std::map<std::string, int> skipped_;

 private:
  KeywordDeck* deck_;
  int depth_ = 0;
  std::string file_;
  std::uint32_t file_index_ = 0;
  int line_ = 0, block_line_ = 0, heading_line_ = 0;
  Block block_ = Block::kNone;
  Widths widths_;
  bool long_ = false;
  bool pending_title_ = false, rigid_done_ = false;
  std::optional<std::string> part_heading_;
  std::optional<DeckElement> solid_header_;
};

void Check(KeywordDeck* deck, const std::set<std::int64_t>& rigid) {
  std::set<std::int64_t> parts;
  for (DeckPart& p : deck->parts) {
    p.rigid = rigid.count(p.material) > 0;
    parts.insert(p.id);
  }
  auto check = [&](const std::vector<DeckElement>& elements, const char* what, std::size_t n) {
    for (const DeckElement& e : elements) {
      const std::string& file = deck->files[e.file];
      if (!parts.count(e.part))
        throw Error(file, e.line,
                    std::string(what) + ": element " + std::to_string(e.id) + " names part " +
                        std::to_string(e.part) + ", which no *PART defines");
      for (std::size_t k = 0; k < n; ++k)
        if (!deck->node_index.count(e.nodes[k]))
          throw Error(file, e.line,
                      std::string(what) + ": element " + std::to_string(e.id) + " names node " +
                          std::to_string(e.nodes[k]) + ", which no *NODE defines");
    }
  };
  for (const DeckMerge& m : deck->merged)
    for (std::int64_t id : {m.main, m.secondary})
      if (!parts.count(id))
        throw Error(deck->files[m.file], m.line,
                    "*CONSTRAINED_RIGID_BODIES: part " + std::to_string(id) +
                        " is not defined by any *PART");
  check(deck->shells, "*ELEMENT_SHELL", 4);
  check(deck->solids, "*ELEMENT_SOLID", 8);
}

KeywordDeck Read(std::string_view text, const std::string& file) {
  KeywordDeck deck;
  std::set<std::int64_t> rigid;
  Parser parser(&deck, 0);
  parser.rigid_materials_ = &rigid;
  parser.Parse(text, file);
  Check(&deck, rigid);
  if (!parser.skipped_.empty()) {
    std::string list;
    for (const auto& [name, count] : parser.skipped_)
      list +=
          (list.empty() ? "" : ", ") + name + (count > 1 ? " (" + std::to_string(count) + ")" : "");
    deck.warnings.push_back(file + ": keywords not read (not needed to draw the deck): " + list);
  }
  return deck;
}

// The polygon's corners with repeated neighbours removed (degenerate faces of tetrahedra and
// pentahedra, triangles written as quads).
std::vector<std::int64_t> Corners(std::initializer_list<std::int64_t> ids) {
  std::vector<std::int64_t> c;
  for (std::int64_t id : ids)
    if (std::find(c.begin(), c.end(), id) == c.end()) c.push_back(id);
  return c;
}

// Hexahedron faces, wound outward for N1..N4 counter-clockwise seen from N5..N8's side
// reversed (the usual LS-DYNA numbering: N1..N4 one face, N5..N8 the opposite one).
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                 {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

}  // namespace

const DeckPart* KeywordDeck::FindPart(std::int64_t id) const {
  for (const DeckPart& p : parts)
    if (p.id == id) return &p;
  return nullptr;
}

std::int64_t KeywordDeck::RigidBodyOf(std::int64_t part) const {
  // Followed through chains (a main part merged into another), at most once round each link.
  for (std::size_t step = 0; step <= merged.size(); ++step) {
    const auto it = std::find_if(merged.begin(), merged.end(),
                                 [&](const DeckMerge& m) { return m.secondary == part; });
    if (it == merged.end()) break;
    part = it->main;
  }
  return part;
}

bool IsKeywordDeckPath(const std::filesystem::path& path) {
  const std::string ext = Upper(path.extension().string());
  return ext == ".K" || ext == ".KEY" || ext == ".DYN";
}

KeywordDeck ParseKeywordDeck(std::string_view text, const std::string& file) {
  return Read(text, file);
}

KeywordDeck ReadKeywordDeck(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path.string());
  return Read(text, path.string());
}

std::string FormatKeywordDeck(const KeywordDeck& deck, bool free_format) {
  std::string out = "*KEYWORD\n";
  char buffer[256];
  if (!deck.title.empty()) out += "*TITLE\n" + deck.title + "\n";
  auto ints = [&](const std::vector<std::int64_t>& v, int w) {
    std::string s;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (free_format) {
        s += (k ? "," : "") + std::to_string(v[k]);
      } else {
        std::snprintf(buffer, sizeof buffer, "%*lld", w, static_cast<long long>(v[k]));
        s += buffer;
      }
    }
    return s + "\n";
  };
  out += "*NODE\n$#   nid               x               y               z      tc      rc\n";
  for (const DeckNode& node : deck.nodes) {
    DeckNode n = node;
    for (int k = 0; k < 3; ++k) n.x[k] += 0.0;  // -0 written as 0
    if (free_format)
      std::snprintf(buffer, sizeof buffer, "%lld,%.9g,%.9g,%.9g\n", static_cast<long long>(n.id),
                    n.x.x(), n.x.y(), n.x.z());
    else
      std::snprintf(buffer, sizeof buffer, "%8lld%16.9g%16.9g%16.9g%8d%8d\n",
                    static_cast<long long>(n.id), n.x.x(), n.x.y(), n.x.z(), 0, 0);
    out += buffer;
  }
  std::set<std::int64_t> rigid;
  for (const DeckPart& p : deck.parts) {
    out += "*PART\n" + p.title + "\n";
    out += ints({p.id, p.section, p.material}, 10);
    if (p.rigid) rigid.insert(p.material);
  }
  for (std::int64_t mid : rigid) {
    out += "*MAT_RIGID\n";
    if (free_format)
      out += std::to_string(mid) + ",7.85e-6,210.0,0.3\n";
    else {
      std::snprintf(buffer, sizeof buffer, "%10lld%10s%10s%10s\n", static_cast<long long>(mid),
                    "7.85e-6", "210.0", "0.3");
      out += buffer;
    }
    out += "        0.        0.        0.\n";
  }
  if (!deck.merged.empty()) out += "*CONSTRAINED_RIGID_BODIES\n";
  for (const DeckMerge& m : deck.merged) out += ints({m.main, m.secondary}, 10);
  if (!deck.shells.empty()) out += "*ELEMENT_SHELL\n";
  for (const DeckElement& e : deck.shells)
    out += ints({e.id, e.part, e.nodes[0], e.nodes[1], e.nodes[2], e.nodes[3]}, 8);
  if (!deck.solids.empty()) out += "*ELEMENT_SOLID\n";
  for (const DeckElement& e : deck.solids) {
    std::vector<std::int64_t> v{e.id, e.part};
    v.insert(v.end(), e.nodes.begin(), e.nodes.end());
    out += ints(v, 8);
  }
  return out + "*END\n";
}

DeckPartMesh PartMesh(const KeywordDeck& deck, std::int64_t part, double metres_per_unit) {
  DeckPartMesh m;
  std::unordered_map<std::int64_t, std::uint32_t> vertex;
  auto index = [&](std::int64_t node) {
    const auto [it, fresh] = vertex.emplace(node, static_cast<std::uint32_t>(m.vertex_node.size()));
    if (fresh) {
      m.vertex_node.push_back(node);
      const Eigen::Vector3d& x = deck.nodes[deck.node_index.at(node)].x;
      m.mesh.positions.push_back((x * metres_per_unit).cast<float>());
    }
    return it->second;
  };
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  auto polygon = [&](const std::vector<std::int64_t>& corners) {
    if (corners.size() < 3) return;
    std::vector<std::uint32_t> v;
    for (std::int64_t id : corners) v.push_back(index(id));
    for (std::size_t k = 1; k + 1 < v.size(); ++k)
      m.mesh.triangles.push_back({v[0], v[k], v[k + 1]});
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % v.size()];
      if (edges.insert({std::min(a, b), std::max(a, b)}).second) m.mesh.edges.push_back({a, b});
    }
  };
  for (const DeckElement& e : deck.shells) {
    if (e.part != part) continue;
    ++m.shells;
    polygon(Corners({e.nodes[0], e.nodes[1], e.nodes[2], e.nodes[3]}));
  }
  // Solid faces keyed by their sorted corners: those met once are outside.
  std::map<std::vector<std::int64_t>, std::pair<int, std::vector<std::int64_t>>> faces;
  std::vector<std::vector<std::int64_t>> order;
  for (const DeckElement& e : deck.solids) {
    if (e.part != part) continue;
    ++m.solids;
    const std::vector<std::int64_t> unique =
        Corners({e.nodes[0], e.nodes[1], e.nodes[2], e.nodes[3], e.nodes[4], e.nodes[5], e.nodes[6],
                 e.nodes[7]});
    std::vector<std::vector<std::int64_t>> element_faces;
    if (unique.size() == 4) {  // a tetrahedron (N4 = N5 = ... = N8): four triangles
      const std::int64_t a = unique[0], b = unique[1], c = unique[2], d = unique[3];
      element_faces = {{a, c, b}, {a, b, d}, {b, c, d}, {c, a, d}};
    } else {
      for (const auto& f : kHexFaces)
        element_faces.push_back(Corners(
            {e.nodes[static_cast<std::size_t>(f[0])], e.nodes[static_cast<std::size_t>(f[1])],
             e.nodes[static_cast<std::size_t>(f[2])], e.nodes[static_cast<std::size_t>(f[3])]}));
    }
    for (const std::vector<std::int64_t>& c : element_faces) {
      if (c.size() < 3) continue;
      std::vector<std::int64_t> key = c;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = faces.emplace(key, std::make_pair(0, c));
      if (fresh) order.push_back(key);
      ++it->second.first;
    }
  }
  for (const auto& key : order) {
    const auto& [count, corners] = faces.at(key);
    if (count != 1) continue;
    ++m.solid_faces;
    polygon(corners);
  }
  return m;
}

}  // namespace crashreel
