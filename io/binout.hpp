#pragma once
/// @file
/// LS-DYNA's `binout` (an LSDA archive, io/lsda.hpp): its nodout and rbdout branches read into
/// an LsDynaHistory (io/lsdyna.hpp), and a summary of every branch for `crashreel info`.
///
/// Pieces: a binout named NAME0000 (four digits at the end: MPP LS-DYNA's binout0000,
/// binout0001, ...) is read with all its siblings NAME0000, NAME0001, ... in order; any other
/// name is one file. Each piece is its own LSDA file. In MPP each processor's piece holds the
/// nodes (rigid bodies) it owns for every state: pieces with the same state times are joined
/// node by node; pieces holding the same nodes at other times (a binout split by size) are
/// joined state by state.
///
/// Branches (LS-DYNA's names): /nodout/metadata (ids, legend: 80 characters per legend_ids
/// entry, title, version, date) and per state /nodout/dNNNNNN (time, x_coordinate,
/// y_coordinate, z_coordinate, one value per id); /rbdout/metadata (ids) and per state
/// /rbdout/dNNNNNN (time, global_x/y/z, dircos_11 ... dircos_33, dircos_ij the row i, column
/// j of the rbdout direction matrix). Other branches (glstat, matsum, rcforc, ...) are listed,
/// not read.

#include <filesystem>
#include <string>
#include <vector>

#include "io/lsdyna.hpp"

namespace crashreel {

/// What one branch of a binout holds.
struct BinoutBranch {
  std::string name;                    ///< "nodout", "rcforc", ...
  std::size_t ids = 0;                 ///< distinct metadata/ids over the pieces (0 when none)
  std::size_t states = 0;              ///< state directories with a time
  double first = 0, last = 0;          ///< their times (file units)
  std::vector<std::string> legend;     ///< titles from metadata/legend
  std::vector<std::string> variables;  ///< of its first state
};

struct BinoutContents {
  std::vector<std::filesystem::path> pieces;
  std::string title, version, date;
  std::vector<BinoutBranch> branches;  ///< merged over the pieces, by name
  std::uint64_t bytes = 0;             ///< of all pieces
};

/// The pieces of the binout `path` names (see above); throws crashreel::Error when it does not
/// exist.
std::vector<std::filesystem::path> BinoutPieces(const std::filesystem::path& path);
/// Whether `path` looks like a binout: its first bytes are an LSDA header.
bool LooksLikeBinout(const std::filesystem::path& path);

/// Reads the nodout and rbdout branches of all pieces. Throws crashreel::Error "file: byte N:
/// message" for a truncated or corrupt piece, and naming the file when it has neither branch.
LsDynaHistory ReadBinout(const std::filesystem::path& path);
/// The summary of every branch.
BinoutContents ReadBinoutContents(const std::filesystem::path& path);

/// How FormatBinout writes.
struct BinoutLayout {
  int pieces = 1;  ///< MPP-style: the nodes and bodies dealt out to the pieces
  bool little_endian = true;
  int length_size = 8, offset_size = 8;
  bool double_coordinates = false;  ///< R8 coordinates and direction cosines (LS-DYNA: R4)
};
/// The pieces (bytes of binout0000, binout0001, ...) of a binout holding `history`'s nodes
/// (/nodout) and rigid bodies (/rbdout) in LS-DYNA's branch layout, one symbol table per
/// state, for tests, fixtures and benchmarks. Each piece needs at least one node or body when
/// the history has any.
std::vector<std::string> FormatBinout(const LsDynaHistory& history,
                                      const BinoutLayout& layout = {});

}  // namespace crashreel
