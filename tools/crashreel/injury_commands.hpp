#pragma once
/// @file
/// The injury-criteria subcommands: `hic`, `criteria` and `padding` (README "Injury criteria").

#include <iosfwd>
#include <vector>

#include "tools/crashreel/args.hpp"

namespace crashreel::cli {

/// The flags each command accepts, for Parse().
std::vector<Flag> HicFlags();
std::vector<Flag> CriteriaFlags();
std::vector<Flag> PaddingFlags();

/// `crashreel hic FILE.csv [--column C | --columns X,Y,Z] [--window 15|36|none|MS]
/// [--from T0] [--to T1] [--cfc 60|180|600|1000] [--iso6487] [--json]`
int HicCommand(const Arguments& a, std::ostream& out);
/// `crashreel criteria CHANNELS.csv [--from T0] [--to T1] [--no-filter] [--json]`
int CriteriaCommand(const Arguments& a, std::ostream& out);
/// `crashreel padding [--mass M] (--speed V | --speeds A:B:STEP) [--stiffness K | --table F]
/// [--window 15|36|none|MS] [--hic-limit H] [--units us|si] [--csv]`
int PaddingCommand(const Arguments& a, std::ostream& out);

}  // namespace crashreel::cli
