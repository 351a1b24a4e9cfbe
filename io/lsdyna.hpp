#pragma once
/// @file
/// LS-DYNA time histories as crashreel reads them, whichever file they came from (ASCII
/// nodout/rbdout, io/lsdyna_ascii.hpp; binout, io/binout.hpp), and their Run.
///
/// Units: an LS-DYNA deck has no units of its own, only the consistent set its author chose
/// (mm, ms, kg; mm, s, tonne; m, s, kg; ...), and no output file records it. crashreel never
/// guesses: a Run is made only with the units the user states (`units:` beside the file in a
/// scene, `--units` on the command line), as `LENGTH-TIME-MASS` ("mm-ms-kg") or as a map
/// { length: mm, time: ms, mass: kg }. The factors come from sim/kinematics/units.hpp.
///
/// The Run: every node becomes a point (named by its legend title when it has one, else by
/// its id), in LS-DYNA's global frame taken as crashreel's ground frame as it is (no axis is
/// swapped); every rigid body becomes a pose track (named by its legend title, else
/// "rb<id>"), its position the rigid body's mass centre and its rotation the matrix whose
/// columns are the three local direction vectors rbdout prints as rows ("principal or user
/// defined local coordinate direction vectors", each written in global components).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/kinematics/run.hpp"

namespace crashreel {

/// A deck's unit system, as stated by the user.
struct LsDynaUnits {
  std::string length = "m", time = "s", mass = "kg";  ///< as named (units.hpp spellings)
  double metres = 1, seconds = 1, kilograms = 1;      ///< SI per unit
  /// "mm-ms-kg" (the names).
  std::string Name() const;
};

/// Parses "LENGTH-TIME-MASS" (e.g. "mm-ms-kg", "mm-s-tonne", "m-s-kg", "in-s-lbm"); throws
/// crashreel::Error (no file) naming what is wrong.
LsDynaUnits ParseLsDynaUnits(std::string_view text);
/// From the three names; throws crashreel::Error for a name of the wrong quantity.
LsDynaUnits MakeLsDynaUnits(const std::string& length, const std::string& time,
                            const std::string& mass);

/// One node's history, in the file's units.
struct LsDynaNode {
  std::int64_t id = 0;
  std::string legend;       ///< title from the legend, empty when none
  PointPositions position;  ///< x/y/z-coordinate, one per time (a binout's from one arena)
};

/// One rigid body's history, in the file's units.
struct LsDynaRigidBody {
  std::int64_t id = 0;
  std::string legend;
  bool nodal = false;                     ///< a nodal rigid body (rbdout "nodal rigid body")
  std::vector<Eigen::Vector3d> position;  ///< global coordinates of the mass centre
  /// Direction cosines per time: row i is local direction vector i in global components (as
  /// rbdout prints "row 1..3"); identity when the file gives none.
  std::vector<Eigen::Matrix3d> rows;
};

/// What one file (or the pieces of one binout) told about nodes and rigid bodies.
struct LsDynaHistory {
  std::string title, version, date;
  std::vector<double> node_times;  ///< in the file's time unit, strictly increasing
  std::vector<LsDynaNode> nodes;
  std::vector<double> body_times;
  std::vector<LsDynaRigidBody> bodies;
};

/// The Run of a history in the stated units (SI inside). `source` names the file(s) in the
/// run and in its tracks. Throws crashreel::Error(source, 0, ...) when it holds neither
/// nodes nor rigid bodies.
/// The history is taken by value: move it in (its node positions become the points').
Run LsDynaRun(LsDynaHistory history, const LsDynaUnits& units, const std::string& source);

/// The message for a missing `units`, naming the file.
[[noreturn]] void ThrowLsDynaUnitsMissing(const std::string& file);

}  // namespace crashreel
