#pragma once
/// @file
/// LS-DYNA's ASCII time-history files `nodout` (nodal histories) and `rbdout` (rigid-body
/// histories), read into an LsDynaHistory (io/lsdyna.hpp), and a writer of both for tests
/// and examples.
///
/// Both start with the deck's title line and a version line ("ls-dyna smp d R13 ... date
/// 10/29/2026"), optionally followed by a legend:
///
///   {BEGIN LEGEND}
///    Entity #        Title
///          7     BARRIER
///   {END LEGEND}
///
/// nodout: one block per output state, introduced by
///   " n o d a l   p r i n t   o u t   f o r   t i m e  s t e p       1   ( at time 0.0E+00 )"
/// then a column line " nodal point  x-disp ... x-coor y-coor z-coor" and one row per node:
/// the id, then twelve fixed-width Fortran E fields (displacements, velocities, accelerations,
/// coordinates). Fields may touch ("-1.50000E+00-3.00000E+00"): each number starts at its sign
/// or after blanks, so any width reads. A three-digit exponent is written without its E
/// ("-1.5000-345" is -1.5e-345, read as -0 since it is below the smallest double). A second
/// block of the same state with columns x-rot ... (the rotations) is read and checked for its
/// node count but not kept. Every state must list the nodes of the first, in its order.
///
/// rbdout: one block per state, "  r i g i d   b o d y   m o t i o n   a t  cycle= N  time=
/// T", then per body " rigid body  ID" (or " nodal rigid body  ID"), its "coordinates:" (x y z
/// of the mass centre), displacements/velocities/accelerations (not kept), the "principal or
/// user defined local coordinate direction vectors" as "row 1..3" (three numbers each; the
/// identity when a body has none), and the same quantities in the local directions (not kept).
///
/// Errors are crashreel::Error "file:line: message": no state header, a row with fewer fields
/// than its column line names, a text where a number belongs, a state listing other nodes or
/// bodies than the first (fewer: "time step 3 (line 40) lists 2 nodes; time step 1 (line 6)
/// listed 3").

#include <filesystem>
#include <string>
#include <string_view>

#include "io/lsdyna.hpp"

namespace crashreel {

/// A Fortran real: "1.5E+00", "-1.5D-03", "1.5-345" (the exponent without E), ".5", "3";
/// blanks around it allowed. nullopt for anything else. Exponents below the double range read
/// as a signed zero, above it as nullopt.
std::optional<double> ParseFortranReal(std::string_view field);

/// Which file a text is, from its state headers: "nodout", "rbdout", or "" for neither.
std::string LsDynaAsciiKind(std::string_view text);

LsDynaHistory ParseNodout(std::string_view text, const std::string& file);
LsDynaHistory ParseRbdout(std::string_view text, const std::string& file);
/// Reads either file (the kind from its contents).
LsDynaHistory ReadLsDynaAscii(const std::filesystem::path& path);

/// nodout text of `history`'s nodes: LS-DYNA's layout, ids in 10 columns, fields of
/// `digits` + 7 characters (12 for digits = 5, as LS-DYNA writes them), exponents of three
/// digits without E. Displacements are coordinates minus the first state's, velocities and
/// accelerations are written as zero. A legend is written when any node has a title.
std::string FormatNodout(const LsDynaHistory& history, int digits = 5);
/// rbdout text of `history`'s rigid bodies, in LS-DYNA's layout (the same number fields).
std::string FormatRbdout(const LsDynaHistory& history, int digits = 5);

}  // namespace crashreel
