#include "io/lsdyna_ascii.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

constexpr std::string_view kNodeHeader = "n o d a l   p r i n t   o u t   f o r   t i m e  s t e p";
constexpr std::string_view kBodyHeader = "r i g i d   b o d y   m o t i o n   a t";

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// The text's lines (CR-LF and CR accepted), 1-based numbers are index + 1.
std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      lines.push_back(text.substr(start, i - start));
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

// Splits a run of Fortran numbers that may touch into fields: a number is an optional sign,
// digits with at most one '.', and an exponent (E/D with optional sign, or a bare sign after
// a mantissa holding a '.'); the next number starts after it. Returns false at a number
// that is malformed (*bad is the index where it starts).
bool SplitNumbers(std::string_view s, std::vector<std::string_view>* out, std::size_t* bad) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (IsBlank(s[i])) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (s[i] == '+' || s[i] == '-') ++i;
    bool digits = false, dot = false;
    while (i < s.size() && (IsDigit(s[i]) || (s[i] == '.' && !dot))) {
      if (s[i] == '.')
        dot = true;
      else
        digits = true;
      ++i;
    }
    if (!digits) {
      *bad = start;
      return false;
    }
    if (i < s.size()) {
      const char c = s[i];
      const bool letter = c == 'E' || c == 'e' || c == 'D' || c == 'd';
      const bool bare = dot && (c == '+' || c == '-') && i + 1 < s.size() && IsDigit(s[i + 1]);
      if (letter || bare) {
        ++i;
        if (letter && i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        const std::size_t e = i;
        while (i < s.size() && IsDigit(s[i])) ++i;
        if (i == e) {
          *bad = start;
          return false;
        }
      }
    }
    if (i < s.size() && !IsBlank(s[i]) && s[i] != '+' && s[i] != '-') {
      *bad = start;
      return false;
    }
    out->push_back(s.substr(start, i - start));
  }
  return true;
}

[[noreturn]] void Fail(const std::string& file, std::size_t index, const std::string& message) {
  throw Error(file, static_cast<int>(index + 1), message);
}

// The numbers of `s`, exactly `count` of them (or at least `count` when `at_least`).
std::vector<double> Numbers(std::string_view s, std::size_t count, const std::string& file,
                            std::size_t line, const std::string& what, bool at_least = false) {
  std::vector<std::string_view> fields;
  std::size_t bad = 0;
  if (!SplitNumbers(s, &fields, &bad)) {
    // The number at fault, from where it starts to the next blank.
    std::size_t to = bad;
    while (to < s.size() && !IsBlank(s[to])) ++to;
    Fail(file, line, what + ": '" + std::string(s.substr(bad, to - bad)) + "' is not a number");
  }
  if (fields.size() < count || (!at_least && fields.size() > count))
    Fail(file, line,
         what + " has " + std::to_string(fields.size()) + " numbers; " + std::to_string(count) +
             " expected");
  std::vector<double> v;
  for (const std::string_view f : fields) {
    const std::optional<double> x = ParseFortranReal(f);
    if (!x) Fail(file, line, what + ": '" + std::string(f) + "' is out of range");
    v.push_back(*x);
  }
  return v;
}

std::int64_t ParseId(std::string_view s, const std::string& file, std::size_t line,
                     const char* what) {
  s = Trim(s);
  std::int64_t v = 0;
  if (s.empty() || s.size() > 18) Fail(file, line, std::string(what) + " id missing or too long");
  for (char c : s) {
    if (!IsDigit(c))
      Fail(file, line, std::string(what) + " id '" + std::string(s) + "' is not a whole number");
    v = v * 10 + (c - '0');
  }
  return v;
}

// Title, version line and legend at the top.
struct Head {
  std::string title, version;
  std::map<std::int64_t, std::string> legend;
};

Head ReadHead(const std::vector<std::string_view>& lines, const std::string& file) {
  Head h;
  if (!lines.empty()) h.title = std::string(Trim(lines[0]));
  if (lines.size() > 1) h.version = std::string(Trim(lines[1]));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (Trim(lines[i]) != "{BEGIN LEGEND}") continue;
    for (std::size_t j = i + 1;; ++j) {
      if (j >= lines.size()) Fail(file, i, "{BEGIN LEGEND} without {END LEGEND}");
      const std::string_view l = Trim(lines[j]);
      if (l == "{END LEGEND}") break;
      if (l.empty() || !IsDigit(l[0])) continue;  // the "Entity #  Title" line
      std::size_t k = 0;
      while (k < l.size() && IsDigit(l[k])) ++k;
      h.legend[ParseId(l.substr(0, k), file, j, "legend")] = std::string(Trim(l.substr(k)));
    }
    break;
  }
  return h;
}

std::string VersionOf(const std::string& line) {
  return std::string(Trim(line.substr(0, line.find("date"))));
}
std::string DateOf(const std::string& line) {
  const std::size_t d = line.find("date");
  return d == std::string::npos ? "" : std::string(Trim(line.substr(d + 4)));
}

// The number after `key` on a header line.
double HeaderNumber(std::string_view line, std::string_view key, const std::string& file,
                    std::size_t index) {
  const std::size_t at = line.find(key);
  if (at == std::string_view::npos)
    Fail(file, index, "state header without '" + std::string(key) + "'");
  std::string_view rest = line.substr(at + key.size());
  const std::size_t end = rest.find_first_of(")");
  rest = Trim(rest.substr(0, end));
  const std::size_t blank = rest.find_first_of(" \t");
  const std::optional<double> v = ParseFortranReal(rest.substr(0, blank));
  if (!v)
    Fail(file, index,
         "state header: '" + std::string(rest.substr(0, blank)) + "' after '" + std::string(key) +
             "' is not a number");
  return *v;
}

void CheckTime(const std::vector<double>& times, double t, const std::string& file,
               std::size_t index) {
  if (!std::isfinite(t)) Fail(file, index, "state time is not finite");
  if (!times.empty() && t < times.back())
    Fail(file, index,
         "state time goes backwards (" + std::to_string(t) + " after " +
             std::to_string(times.back()) + ")");
}

std::string Fortran(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*E", digits, v);
  std::string s = buffer;
  // Fortran's Ew.d drops the E of a three-digit exponent.
  const std::size_t e = s.find('E');
  if (e != std::string::npos && s.size() - e - 2 > 2) s.erase(e, 1);
  const std::size_t width = static_cast<std::size_t>(digits) + 7;
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

std::string Legend(const LsDynaHistory& h, bool nodes) {
  bool any = false;
  std::string out = "{BEGIN LEGEND}\n Entity #        Title\n";
  auto row = [&](std::int64_t id, const std::string& name) {
    if (name.empty()) return;
    any = true;
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%9lld     ", static_cast<long long>(id));
    out += buffer + name + "\n";
  };
  if (nodes)
    for (const LsDynaNode& n : h.nodes) row(n.id, n.legend);
  else
    for (const LsDynaRigidBody& b : h.bodies) row(b.id, b.legend);
  out += "{END LEGEND}\n";
  return any ? out : "";
}

std::string HeadText(const LsDynaHistory& h) {
  return " " + h.title + "\n                         " +
         (h.version.empty() ? std::string("ls-dyna") : h.version) + "            date " +
         (h.date.empty() ? std::string("01/01/2000") : h.date) + "\n";
}

}  // namespace

std::optional<double> ParseFortranReal(std::string_view field) {
  field = Trim(field);
  if (field.empty() || field.size() > 60) return std::nullopt;
  std::string s;
  std::size_t i = 0;
  if (field[i] == '+' || field[i] == '-') s += field[i++];
  bool digits = false, dot = false;
  while (i < field.size() && (IsDigit(field[i]) || (field[i] == '.' && !dot))) {
    if (field[i] == '.')
      dot = true;
    else
      digits = true;
    s += field[i++];
  }
  if (!digits) return std::nullopt;
  bool negative_exponent = false;
  if (i < field.size()) {
    char c = field[i];
    if (c == 'E' || c == 'e' || c == 'D' || c == 'd') {
      ++i;
      if (i >= field.size()) return std::nullopt;
      c = field[i];
    } else if (!dot) {
      return std::nullopt;  // "12-3" is not a Fortran real
    }
    s += 'E';
    if (c == '+' || c == '-') {
      negative_exponent = c == '-';
      s += c;
      ++i;
    }
    const std::size_t e = i;
    while (i < field.size() && IsDigit(field[i])) s += field[i++];
    if (i == e) return std::nullopt;
  }
  if (i != field.size()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  if (errno == ERANGE) {
    if (!negative_exponent && std::isinf(v)) return std::nullopt;
    if (std::abs(v) < 1e-300) return s[0] == '-' ? -0.0 : 0.0;
  }
  return v;
}

std::string LsDynaAsciiKind(std::string_view text) {
  if (text.find(kNodeHeader) != std::string_view::npos) return "nodout";
  if (text.find(kBodyHeader) != std::string_view::npos) return "rbdout";
  return "";
}

LsDynaHistory ParseNodout(std::string_view text, const std::string& file) {
  const std::vector<std::string_view> lines = Lines(text);
  const Head head = ReadHead(lines, file);
  LsDynaHistory h;
  h.title = head.title;
  h.version = VersionOf(head.version);
  h.date = DateOf(head.version);
  std::size_t first_block_line = 0;
  std::size_t state = 0;  // states read (translational blocks)
  std::size_t i = 0;
  while (i < lines.size()) {
    const std::string_view line = lines[i];
    if (line.find(kNodeHeader) == std::string_view::npos) {
      ++i;
      continue;
    }
    const std::size_t header = i;
    const double t = HeaderNumber(line, "at time", file, i);
    ++i;
    while (i < lines.size() && Trim(lines[i]).empty()) ++i;
    if (i >= lines.size() || Trim(lines[i]).rfind("nodal point", 0) != 0)
      Fail(file, std::min(i, lines.size() - 1),
           "a nodout state header must be followed by the column line 'nodal point ...'");
    const std::string_view columns = Trim(lines[i]).substr(11);
    std::vector<std::string> names;
    for (std::string_view c : Split(columns, ' '))
      if (!Trim(c).empty()) names.emplace_back(Trim(c));
    const bool rotations = columns.find("x-rot") != std::string_view::npos;
    std::size_t ncol = 12, x_col = 9;
    if (rotations) {
      ncol = 9;
    } else {
      std::size_t found = names.size();
      for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == "x-coor") found = c;
      if (found == names.size() || found + 3 > names.size())
        Fail(file, i, "nodout column line without x-coor y-coor z-coor");
      ncol = names.size();
      x_col = found;
    }
    const std::size_t column_line = i;
    ++i;
    std::size_t row = 0;
    for (; i < lines.size(); ++i) {
      const std::string_view l = lines[i];
      if (Trim(l).empty() || l.find(kNodeHeader) != std::string_view::npos) break;
      const std::string_view s = Trim(l);
      // The id runs to the first blank or sign (a negative first field may touch it).
      std::size_t k = 0;
      while (k < s.size() && !IsBlank(s[k]) && s[k] != '-' && s[k] != '+') ++k;
      const std::int64_t id = ParseId(s.substr(0, k), file, i, "node");
      const std::vector<double> v =
          Numbers(s.substr(k), ncol, file, i,
                  "node " + std::to_string(id) + "'s row (the column line, line " +
                      std::to_string(column_line + 1) + ", names " + std::to_string(ncol) + ")");
      if (rotations) {
        if (state == 0 || row >= h.nodes.size() || h.nodes[row].id != id)
          Fail(file, i,
               "rotation row of node " + std::to_string(id) +
                   " does not follow the nodes of its state");
        ++row;
        continue;
      }
      if (state == 0) {
        LsDynaNode n;
        n.id = id;
        if (auto it = head.legend.find(id); it != head.legend.end()) n.legend = it->second;
        h.nodes.push_back(std::move(n));
      } else if (row >= h.nodes.size() || h.nodes[row].id != id) {
        Fail(file, i,
             "time step " + std::to_string(state + 1) + " lists node " + std::to_string(id) +
                 " where time step 1 (line " + std::to_string(first_block_line + 1) + ") listed " +
                 (row < h.nodes.size() ? "node " + std::to_string(h.nodes[row].id)
                                       : std::string("no more nodes")));
      }
      h.nodes[row].position.emplace_back(v[x_col], v[x_col + 1], v[x_col + 2]);
      ++row;
    }
    if (row != h.nodes.size() || row == 0) {
      const std::string what = rotations ? "rotations of time step " : "time step ";
      Fail(file, i >= lines.size() ? lines.size() - 1 : i,
           what + std::to_string(rotations ? state : state + 1) + " (line " +
               std::to_string(header + 1) + ") lists " + std::to_string(row) + " nodes" +
               (state == 0 && !rotations
                    ? std::string()
                    : "; time step 1 (line " + std::to_string(first_block_line + 1) + ") listed " +
                          std::to_string(h.nodes.size())));
    }
    if (!rotations) {
      CheckTime(h.node_times, t, file, header);
      if (state == 0) first_block_line = header;
      h.node_times.push_back(t);
      ++state;
    }
  }
  if (state == 0)
    Fail(file, 0, "no nodout state ('n o d a l   p r i n t   o u t   f o r   t i m e  s t e p')");
  return h;
}

LsDynaHistory ParseRbdout(std::string_view text, const std::string& file) {
  const std::vector<std::string_view> lines = Lines(text);
  const Head head = ReadHead(lines, file);
  LsDynaHistory h;
  h.title = head.title;
  h.version = VersionOf(head.version);
  h.date = DateOf(head.version);
  std::size_t state = 0, first_block_line = 0, header = 0, body = 0;
  LsDynaRigidBody* current = nullptr;
  bool have_coordinates = false, local = false;
  int rows = 0;
  auto end_body = [&](std::size_t at) {
    if (!current) return;
    if (!have_coordinates)
      Fail(file, at, "rigid body " + std::to_string(current->id) + " has no coordinates:");
    if (rows != 0 && rows != 3)
      Fail(file, at,
           "rigid body " + std::to_string(current->id) + " has " + std::to_string(rows) +
               " direction rows; 3 expected");
    if (rows == 0) current->rows.push_back(Eigen::Matrix3d::Identity());
    current = nullptr;
  };
  auto end_state = [&](std::size_t at) {
    end_body(at);
    if (state > 0 && body != h.bodies.size())
      Fail(file, at,
           "time step " + std::to_string(state) + " (line " + std::to_string(header + 1) +
               ") lists " + std::to_string(body) + " rigid bodies; time step 1 (line " +
               std::to_string(first_block_line + 1) + ") listed " +
               std::to_string(h.bodies.size()));
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = lines[i];
    const std::string_view s = Trim(line);
    if (line.find(kBodyHeader) != std::string_view::npos) {
      end_state(i);
      const double t = HeaderNumber(line, "time=", file, i);
      CheckTime(h.body_times, t, file, i);
      h.body_times.push_back(t);
      if (state == 0) first_block_line = i;
      header = i;
      ++state;
      body = 0;
      continue;
    }
    const bool nodal = s.rfind("nodal rigid body", 0) == 0;
    if (nodal || s.rfind("rigid body", 0) == 0) {
      if (state == 0) Fail(file, i, "rigid body before the first state header");
      end_body(i);
      const std::int64_t id =
          ParseId(s.substr(nodal ? 16 : 10), file, i, nodal ? "nodal rigid body" : "rigid body");
      if (state == 1) {
        LsDynaRigidBody b;
        b.id = id;
        b.nodal = nodal;
        if (auto it = head.legend.find(id); it != head.legend.end()) b.legend = it->second;
        h.bodies.push_back(std::move(b));
      } else if (body >= h.bodies.size() || h.bodies[body].id != id) {
        Fail(file, i,
             "time step " + std::to_string(state) + " lists rigid body " + std::to_string(id) +
                 " where time step 1 (line " + std::to_string(first_block_line + 1) + ") listed " +
                 (body < h.bodies.size() ? "rigid body " + std::to_string(h.bodies[body].id)
                                         : std::string("no more bodies")));
      }
      current = &h.bodies[body++];
      have_coordinates = local = false;
      rows = 0;
      continue;
    }
    if (!current) continue;
    if (s.rfind("output in principal", 0) == 0) {
      local = true;
      continue;
    }
    if (s.rfind("coordinates:", 0) == 0 && !local) {
      if (have_coordinates) Fail(file, i, "rigid body coordinates: given twice");
      const std::vector<double> v = Numbers(s.substr(12), 3, file, i, "coordinates");
      current->position.emplace_back(v[0], v[1], v[2]);
      have_coordinates = true;
    } else if (s.rfind("row ", 0) == 0) {
      const std::size_t n = s.size() > 4 ? static_cast<std::size_t>(s[4] - '0') : 0;
      if (n != static_cast<std::size_t>(rows) + 1 || n > 3)
        Fail(file, i,
             "'" + std::string(s.substr(0, 5)) + "' out of order (row " + std::to_string(rows + 1) +
                 " expected)");
      const std::vector<double> v = Numbers(s.substr(5), 3, file, i, std::string(s.substr(0, 5)));
      if (rows == 0) current->rows.push_back(Eigen::Matrix3d::Identity());
      current->rows.back().row(rows) = Eigen::RowVector3d(v[0], v[1], v[2]);
      ++rows;
    } else if (s.rfind("displacements:", 0) == 0 || s.rfind("velocities:", 0) == 0 ||
               s.rfind("accelerations:", 0) == 0) {
      const std::size_t colon = s.find(':');
      Numbers(s.substr(colon + 1), 3, file, i, std::string(s.substr(0, colon + 1)), true);
    }
  }
  end_state(lines.empty() ? 0 : lines.size() - 1);
  if (state == 0) Fail(file, 0, "no rbdout state ('r i g i d   b o d y   m o t i o n   a t ...')");
  if (h.bodies.empty()) Fail(file, static_cast<std::size_t>(first_block_line), "no rigid body");
  return h;
}

LsDynaHistory ReadLsDynaAscii(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path.string());
  const std::string kind = LsDynaAsciiKind(text);
  if (kind == "nodout") return ParseNodout(text, path.string());
  if (kind == "rbdout") return ParseRbdout(text, path.string());
  throw Error(path.string(), 0,
              "neither a nodout nor an rbdout (no LS-DYNA state header in the file)");
}

std::string FormatNodout(const LsDynaHistory& h, int digits) {
  std::string out = HeadText(h) + "\n" + Legend(h, true) + "\n\n";
  for (std::size_t k = 0; k < h.node_times.size(); ++k) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "\n\n n o d a l   p r i n t   o u t   f o r   t i m e  s t e p%8zu"
                  "                              ( at time %.7E )\n\n",
                  k + 1, h.node_times[k]);
    out += buffer;
    out +=
        " nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel  "
        "    x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n";
    for (const LsDynaNode& n : h.nodes) {
      std::snprintf(buffer, sizeof buffer, "%10lld", static_cast<long long>(n.id));
      out += buffer;
      const Eigen::Vector3d d = n.position[k] - n.position[0];
      for (int c = 0; c < 3; ++c) out += Fortran(d[c], digits);
      for (int c = 0; c < 6; ++c) out += Fortran(0, digits);
      for (int c = 0; c < 3; ++c) out += Fortran(n.position[k][c], digits);
      out += "\n";
    }
  }
  return out;
}

std::string FormatRbdout(const LsDynaHistory& h, int digits) {
  std::string out = HeadText(h) + "\n" + Legend(h, false);
  const std::string zeros6 = [&] {
    std::string z;
    for (int c = 0; c < 6; ++c) z += Fortran(0, digits);
    return z;
  }();
  for (std::size_t k = 0; k < h.body_times.size(); ++k) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "1\n\n  r i g i d   b o d y   m o t i o n   a t  cycle=%8zu    time= %.6E\n",
                  k * 100, h.body_times[k]);
    out += buffer;
    for (const LsDynaRigidBody& b : h.bodies) {
      std::snprintf(buffer, sizeof buffer, "\n %s%8lld\n",
                    b.nodal ? "nodal rigid body" : "rigid body", static_cast<long long>(b.id));
      out += buffer;
      out +=
          "   global             x           y           z          x-rot       y-rot       "
          "z-rot\n";
      out += "   coordinates:  ";
      for (int c = 0; c < 3; ++c) out += Fortran(b.position[k][c], digits);
      out += "\n displacements:  ";
      const Eigen::Vector3d d = b.position[k] - b.position[0];
      for (int c = 0; c < 3; ++c) out += Fortran(d[c], digits);
      for (int c = 0; c < 3; ++c) out += Fortran(0, digits);
      out += "\n    velocities:  " + zeros6 + "\n accelerations:  " + zeros6 + "\n";
      out +=
          "\nprincipal or user defined local coordinate direction vectors\n"
          "                     a           b           c\n";
      for (int r = 0; r < 3; ++r) {
        out += "     row " + std::to_string(r + 1) + "  ";
        for (int c = 0; c < 3; ++c) out += Fortran(b.rows[k](r, c), digits);
        out += "\n";
      }
      out +=
          "\n output in principal or user defined local coordinate directions\n"
          "                      a           b           c          a-rot       b-rot       "
          "c-rot\n";
      out += " displacements:  " + zeros6 + "\n    velocities:  " + zeros6 +
             "\n accelerations:  " + zeros6 + "\n";
    }
  }
  return out;
}

}  // namespace crashreel
