#pragma once
/// @file
/// `crashreel info FILE [--units L-T-M]` for LS-DYNA's nodout, rbdout and binout (all pieces):
/// title, version, the nodes and rigid bodies (ids and legend titles), state count and time
/// range, the other branches of a binout, and the units: none are recorded in these files,
/// so the summary says so, or shows the units the user stated with --units (and the time range
/// in seconds).

#include <iosfwd>
#include <string>

#include "tools/crashreel/args.hpp"

namespace crashreel::cli {

/// Whether `path` is an LS-DYNA output file crashreel reads (a binout by its LSDA header,
/// nodout and rbdout by their names).
bool IsLsDynaFile(const std::string& path);
/// Prints the summary of the one positional LS-DYNA file. Returns the exit code.
int LsDynaInfoCommand(const Arguments& a, std::ostream& out, std::ostream& err);

}  // namespace crashreel::cli
