#include "tools/crashreel/lsdyna_info.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>

#include "io/binout.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/run_file.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::cli {
namespace {

std::string G(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string States(std::size_t n, double first, double last, const LsDynaUnits* units) {
  std::string s = std::to_string(n) + (n == 1 ? " state" : " states");
  if (n == 0) return s;
  s += ", t = " + G(first) + " .. " + G(last);
  if (units)
    s += " " + units->time + " (" + G(first * units->seconds) + " .. " + G(last * units->seconds) +
         " s)";
  else
    s += " (the deck's time unit)";
  return s;
}

// Up to 12 "id  title" lines.
template <class T>
void PrintIds(const std::vector<T>& items, std::ostream& out) {
  const std::size_t shown = std::min<std::size_t>(items.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "  %10lld", static_cast<long long>(items[i].id));
    out << buffer;
    if (!items[i].legend.empty()) out << "  " << items[i].legend;
    out << "\n";
  }
  if (items.size() > shown) out << "  ... and " << items.size() - shown << " more\n";
}

void PrintUnits(const LsDynaUnits* units, std::ostream& out) {
  if (units)
    out << "units     " << units->Name() << " (as stated with --units)\n";
  else
    out << "units     not recorded in LS-DYNA files; state the deck's with --units (e.g. "
           "mm-ms-kg), and as units: beside the file in a scene\n";
}

void PrintHistory(const LsDynaHistory& h, const LsDynaUnits* units, std::ostream& out) {
  if (!h.nodes.empty()) {
    out << "nodes     " << h.nodes.size() << ", "
        << States(h.node_times.size(), h.node_times.front(), h.node_times.back(), units) << "\n";
    PrintIds(h.nodes, out);
  }
  if (!h.bodies.empty()) {
    out << "rigid bodies " << h.bodies.size() << ", "
        << States(h.body_times.size(), h.body_times.front(), h.body_times.back(), units) << "\n";
    PrintIds(h.bodies, out);
  }
}

}  // namespace

bool IsLsDynaFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const std::string format = [&] {
    try {
      return RunFormatOf(path);
    } catch (const Error&) {
      return std::string();
    }
  }();
  return format == "binout" || format == "nodout" || format == "rbdout";
}

int LsDynaInfoCommand(const Arguments& a, std::ostream& out, std::ostream&) {
  if (a.positional.size() != 1) throw UsageError("'info' takes one file");
  const std::string& path = a.positional[0];
  std::optional<LsDynaUnits> units;
  if (const std::string* u = a.Value("--units")) {
    try {
      units = ParseLsDynaUnits(*u);
    } catch (const Error& e) {
      throw UsageError(std::string("--units: ") + e.what());
    }
  }
  const LsDynaUnits* stated = units ? &*units : nullptr;
  const std::string format = RunFormatOf(path);
  if (format != "binout") {
    const LsDynaHistory h = ReadLsDynaAscii(path);
    out << "file      " << path << ": LS-DYNA " << LsDynaAsciiKind(ReadTextFile(path))
        << " (ASCII)\n";
    out << "title     " << h.title << "\n";
    out << "version   " << h.version << (h.date.empty() ? "" : " (" + h.date + ")") << "\n";
    PrintUnits(stated, out);
    PrintHistory(h, stated, out);
    return 0;
  }
  const BinoutContents c = ReadBinoutContents(path);
  out << "file      " << path << ": LS-DYNA binout, " << c.pieces.size()
      << (c.pieces.size() == 1 ? " piece" : " pieces") << " (" << c.bytes << " bytes)\n";
  if (c.pieces.size() > 1)
    for (const auto& p : c.pieces) out << "  " << p.string() << "\n";
  out << "title     " << c.title << "\n";
  out << "version   " << c.version << (c.date.empty() ? "" : " (" + c.date + ")") << "\n";
  PrintUnits(stated, out);
  bool motion = false;
  for (const BinoutBranch& b : c.branches)
    if (b.name == "nodout" || b.name == "rbdout") motion = true;
  if (motion) PrintHistory(ReadBinout(path), stated, out);
  out << "branches  " << c.branches.size() << "\n";
  for (const BinoutBranch& b : c.branches) {
    out << "  " << b.name << ": ";
    if (b.ids > 0) out << b.ids << (b.ids == 1 ? " id, " : " ids, ");
    out << States(b.states, b.first, b.last, stated);
    if (b.name != "nodout" && b.name != "rbdout") out << " (listed, not read)";
    out << "\n";
  }
  return 0;
}

}  // namespace crashreel::cli
