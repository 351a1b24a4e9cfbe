#pragma once
/// @file
/// An LS-DYNA keyword deck (`.k`, `.key`, `.dyn`) as far as drawing it needs: nodes, shell and
/// solid elements, parts and which of them are rigid, following `*INCLUDE`s.
///
/// Read (card layouts from the LS-DYNA Keyword User's Manual): `*KEYWORD` (first; `LONG=Y`
/// makes every card long), `*TITLE`, `*NODE` (NID I8, X Y Z E16, TC RC I8), `*ELEMENT_SHELL`
/// (EID PID N1..N4 [N5..N8] I8; a triangle repeats N3 as N4), `*ELEMENT_SOLID` (EID PID N1..N8
/// I8 on one card, or EID PID on one card and N1..N10 on the next, where N9/N10 make a 10-node
/// tetrahedron drawn by its corners; tetrahedra and pentahedra repeat nodes), `*PART` (a heading
/// line, then PID SECID MID ... I10), `*MAT_RIGID` /
/// `*MAT_020` (MID first on its first card; `_TITLE` puts a title line before it),
/// `*CONSTRAINED_RIGID_BODIES` (PIDL PIDC I10: a rigid part merged into another's body), `*INCLUDE`
/// (file names, one a line, relative to the including file), `*END`. A card is fixed-width
/// unless it holds a comma (free format: fields between commas). A keyword ending in `%` has
/// 10-wide integer fields, one ending in `+` (or any under `*KEYWORD LONG=Y`) 20-wide fields.
/// `$` lines are comments. Other keywords are skipped and listed once in the warnings.
///
/// Bad input throws crashreel::Error(file, line, ...): a field that is not a number, a card
/// cut short (a `*PART` heading without its card, a solid's missing node card), an element
/// naming a node or part the deck does not define, a node defined twice.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel {

struct DeckNode {
  std::int64_t id = 0;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  ///< deck units
};

struct DeckPart {
  std::int64_t id = 0;
  std::string title;
  std::int64_t section = 0, material = 0;
  bool rigid = false;  ///< its material is a *MAT_RIGID
  std::string file;
  int line = 0;  ///< of its *PART card
};

/// A shell (4 nodes, N4 == N3 for a triangle) or a solid (8 nodes, repeated for tetrahedra and
/// pentahedra).
struct DeckElement {
  std::int64_t id = 0, part = 0;
  std::array<std::int64_t, 8> nodes{};
  std::uint32_t file = 0;  ///< index into KeywordDeck::files
  int line = 0;
};

/// A `*CONSTRAINED_RIGID_BODIES` card: rigid part `secondary` merged into `main`'s rigid body.
struct DeckMerge {
  std::int64_t main = 0, secondary = 0;
  std::uint32_t file = 0;
  int line = 0;
};

struct KeywordDeck {
  std::string title;
  std::vector<DeckNode> nodes;  ///< in the order defined
  std::unordered_map<std::int64_t, std::size_t> node_index;
  std::vector<DeckPart> parts;
  std::vector<DeckElement> shells, solids;
  std::vector<DeckMerge> merged;
  std::vector<std::string> files;  ///< the deck and the files it includes
  std::vector<std::string> warnings;

  const DeckPart* FindPart(std::int64_t id) const;
  /// The part whose rigid body moves rigid part `part`: its own, or the main part it is merged
  /// into by *CONSTRAINED_RIGID_BODIES (followed through chains).
  std::int64_t RigidBodyOf(std::int64_t part) const;
};

/// Reads a deck and its includes. Throws crashreel::Error naming the file and line.
KeywordDeck ReadKeywordDeck(const std::filesystem::path& path);
/// A deck's text (`file` for messages and as the folder includes are found in).
KeywordDeck ParseKeywordDeck(std::string_view text, const std::string& file);

/// Writes a deck of nodes, parts (rigid ones with a *MAT_RIGID of their material), shells and
/// solids: fixed-width cards, or free-format (comma) cards. For fixtures and round trips.
std::string FormatKeywordDeck(const KeywordDeck& deck, bool free_format = false);

/// Whether a path names a keyword deck by its extension (.k, .key, .dyn).
bool IsKeywordDeckPath(const std::filesystem::path& path);

/// One part's surface: its shells, and the faces of its solids that no other solid of the part
/// shares (the outer skin), in deck coordinates times `metres_per_unit`. Vertex i is node
/// `vertex_node[i]`; edges are the element outlines (no triangulation diagonals).
struct DeckPartMesh {
  Mesh mesh;
  std::vector<std::int64_t> vertex_node;
  std::size_t shells = 0, solids = 0, solid_faces = 0;  ///< solid faces drawn (outer ones)
};
DeckPartMesh PartMesh(const KeywordDeck& deck, std::int64_t part, double metres_per_unit);

}  // namespace crashreel
