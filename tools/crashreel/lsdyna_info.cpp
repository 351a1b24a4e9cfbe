#include "tools/crashreel/lsdyna_info.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>

#include "io/binout.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/lsdyna_deck.hpp"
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

void DeckInfo(const std::string& path, const LsDynaUnits* units, std::ostream& out,
              std::ostream& err) {
  const KeywordDeck deck = ReadKeywordDeck(path);
  for (const std::string& w : deck.warnings) err << "warning: " << w << "\n";
  out << "file      " << path << ": LS-DYNA keyword deck";
  if (deck.files.size() > 1) out << " (and " << deck.files.size() - 1 << " included)";
  out << "\n";
  for (std::size_t i = 1; i < deck.files.size(); ++i) out << "  " << deck.files[i] << "\n";
  out << "title     " << deck.title << "\n";
  if (units)
    out << "units     " << units->Name() << " (as stated with --units)\n";
  else
    out << "units     not recorded in a deck; state them with --units (e.g. mm-ms-kg), and as "
           "model: { file, units } in a scene\n";
  out << "nodes     " << deck.nodes.size() << "\n";
  out << "elements  " << deck.shells.size() << " shells, " << deck.solids.size() << " solids\n";
  std::size_t rigid = 0;
  for (const DeckPart& p : deck.parts) rigid += p.rigid ? 1 : 0;
  out << "parts     " << deck.parts.size() << " (" << rigid << " rigid: *MAT_RIGID)\n";
  for (const DeckPart& p : deck.parts) {
    const DeckPartMesh m = PartMesh(deck, p.id, 1.0);
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "  %10lld  %-11s %6zu shells %6zu solids (%zu outer faces)  ",
                  static_cast<long long>(p.id), p.rigid ? "rigid" : "deformable", m.shells,
                  m.solids, m.solid_faces);
    out << buffer << p.title << "\n";
  }
  for (const DeckMerge& m : deck.merged)
    out << "merged    part " << m.secondary << " into part " << m.main
        << "'s rigid body (*CONSTRAINED_RIGID_BODIES)\n";
  if (!deck.nodes.empty()) {
    Eigen::AlignedBox3d box;
    for (const DeckNode& n : deck.nodes) box.extend(n.x);
    const char* axes = "xyz";
    out << "bounds   ";
    for (int k = 0; k < 3; ++k)
      out << " " << axes[k] << " " << G(box.min()[k] + 0.0) << " .. " << G(box.max()[k] + 0.0)
          << (k < 2 ? "," : "");
    if (units)
      out << " " << units->length << " (x " << G(box.min().x() * units->metres) << " .. "
          << G(box.max().x() * units->metres) << " m)";
    else
      out << " (the deck's length unit)";
    out << "\n";
  }
}

}  // namespace

bool IsLsDynaFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  if (IsKeywordDeckPath(path)) return true;
  const std::string format = [&] {
    try {
      return RunFormatOf(path);
    } catch (const Error&) {
      return std::string();
    }
  }();
  return format == "binout" || format == "nodout" || format == "rbdout";
}

int LsDynaInfoCommand(const Arguments& a, std::ostream& out, std::ostream& err) {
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
  if (IsKeywordDeckPath(path)) {
    DeckInfo(path, stated, out, err);
    return 0;
  }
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
