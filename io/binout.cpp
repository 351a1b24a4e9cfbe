#include "io/binout.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>

#include "io/lsda.hpp"
#include "io/text.hpp"
#include "sim/kinematics/bulk_memory.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

std::string Trimmed(const std::string& s) {
  std::string out(Trim(s));
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return std::string(Trim(out));
}

// The state directories of a branch ("/nodout/d000001", ...), in the order of their numbers.
std::vector<std::string> States(const LsdaFile& f, const std::string& branch) {
  std::vector<std::pair<std::uint64_t, std::string>> found;
  const std::string prefix = "/" + branch + "/";
  for (const auto& [dir, vars] : f.directories()) {
    if (dir.rfind(prefix, 0) != 0 || vars.find("time") == vars.end()) continue;
    const std::string rest = dir.substr(prefix.size());
    if (rest.empty() || rest.find('/') != std::string::npos || rest == "metadata") continue;
    std::uint64_t n = 0;
    for (char c : rest)
      if (std::isdigit(static_cast<unsigned char>(c)))
        n = n * 10 + static_cast<std::uint64_t>(c - '0');
    found.emplace_back(n, dir);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& p : found) out.push_back(std::move(p.second));
  return out;
}

std::map<std::int64_t, std::string> Legend(const LsdaFile& f, const std::string& meta) {
  std::map<std::int64_t, std::string> out;
  if (!f.Find(meta, "legend") || !f.Find(meta, "legend_ids")) return out;
  const std::string text = f.Text(meta, "legend");
  const std::vector<std::int64_t> ids = f.Integers(meta, "legend_ids");
  if (ids.empty() || text.size() % ids.size() != 0) return out;
  const std::size_t width = text.size() / ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i) out[ids[i]] = Trimmed(text.substr(i * width, width));
  return out;
}

double StateTime(const LsdaFile& f, const std::string& dir) {
  const std::vector<double> t = f.Numbers(dir, "time");
  if (t.size() != 1)
    throw Error(f.name(), 0,
                dir + "/time holds " + std::to_string(t.size()) + " values; 1 expected");
  return t[0];
}

std::vector<double> Values(const LsdaFile& f, const std::string& dir, const std::string& name,
                           std::size_t count) {
  const std::vector<double> v = f.Numbers(dir, name);
  if (v.size() != count)
    throw Error(f.name(), 0,
                "byte " + std::to_string(f.Find(dir, name)->offset) + ": " + dir + "/" + name +
                    " holds " + std::to_string(v.size()) + " values; metadata/ids names " +
                    std::to_string(count));
  return v;
}

struct Part {
  std::vector<double> times;
  std::vector<LsDynaNode> nodes;
  std::vector<LsDynaRigidBody> bodies;
};

Part ReadNodes(const LsdaFile& f) {
  Part p;
  const std::string meta = "/nodout/metadata";
  if (!f.Find(meta, "ids")) return p;
  const std::vector<std::int64_t> ids = f.Integers(meta, "ids");
  const auto legend = Legend(f, meta);
  for (std::int64_t id : ids) {
    LsDynaNode n;
    n.id = id;
    if (auto it = legend.find(id); it != legend.end()) n.legend = it->second;
    p.nodes.push_back(std::move(n));
  }
  const std::vector<std::string> states = States(f, "nodout");
  // All the positions in one mapping (sim/kinematics/bulk_memory.hpp: a 100 MB binout's nodes
  // are 200 MB of Vector3d, whose page faults cost more than their decoding).
  const auto arena = std::make_shared<BulkArena>(
      ids.size() * (states.size() * sizeof(Eigen::Vector3d) + alignof(Eigen::Vector3d)));
  for (LsDynaNode& n : p.nodes) {
    n.position = PointPositions(BulkAllocator<Eigen::Vector3d>(arena));
    n.position.reserve(states.size());
  }
  for (const std::string& dir : states) {
    p.times.push_back(StateTime(f, dir));
    const auto x = Values(f, dir, "x_coordinate", ids.size());
    const auto y = Values(f, dir, "y_coordinate", ids.size());
    const auto z = Values(f, dir, "z_coordinate", ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) p.nodes[i].position.emplace_back(x[i], y[i], z[i]);
  }
  return p;
}

Part ReadBodies(const LsdaFile& f) {
  Part p;
  const std::string meta = "/rbdout/metadata";
  if (!f.Find(meta, "ids")) return p;
  const std::vector<std::int64_t> ids = f.Integers(meta, "ids");
  const auto legend = Legend(f, meta);
  for (std::int64_t id : ids) {
    LsDynaRigidBody b;
    b.id = id;
    if (auto it = legend.find(id); it != legend.end()) b.legend = it->second;
    p.bodies.push_back(std::move(b));
  }
  for (const std::string& dir : States(f, "rbdout")) {
    p.times.push_back(StateTime(f, dir));
    const auto x = Values(f, dir, "global_x", ids.size());
    const auto y = Values(f, dir, "global_y", ids.size());
    const auto z = Values(f, dir, "global_z", ids.size());
    std::vector<std::vector<double>> c(9);
    const bool has_rows = f.Find(dir, "dircos_11") != nullptr;
    if (has_rows)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          c[static_cast<std::size_t>(3 * i + j)] =
              Values(f, dir, "dircos_" + std::to_string(i + 1) + std::to_string(j + 1), ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      p.bodies[k].position.emplace_back(x[k], y[k], z[k]);
      Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
      if (has_rows)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) m(i, j) = c[static_cast<std::size_t>(3 * i + j)][k];
      p.bodies[k].rows.push_back(m);
    }
  }
  return p;
}

template <class T>
std::vector<std::int64_t> IdsOf(const std::vector<T>& v) {
  std::vector<std::int64_t> ids;
  for (const T& x : v) ids.push_back(x.id);
  return ids;
}

// Joins `next` (from piece `name`) into `into`.
template <class T>
void Join(Part* into, Part next, std::vector<T> Part::*items, const std::string& name,
          const char* what) {
  auto& a = (*into).*items;
  auto& b = next.*items;
  if (b.empty()) return;
  if (a.empty()) {
    *into = std::move(next);
    return;
  }
  if (into->times == next.times) {
    for (T& x : b) a.push_back(std::move(x));
    return;
  }
  if (IdsOf(a) == IdsOf(b)) {
    for (double t : next.times) into->times.push_back(t);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i].position.insert(a[i].position.end(), b[i].position.begin(), b[i].position.end());
      if constexpr (std::is_same_v<T, LsDynaRigidBody>)
        a[i].rows.insert(a[i].rows.end(), b[i].rows.begin(), b[i].rows.end());
    }
    return;
  }
  throw Error(name, 0,
              std::string("its ") + what +
                  " has neither the states nor the ids of the pieces before it; cannot join it");
}

std::vector<LsdaFile> OpenPieces(const fs::path& path) {
  std::vector<LsdaFile> files;
  for (const fs::path& p : BinoutPieces(path)) files.push_back(LsdaFile::Open(p));
  return files;
}

}  // namespace

std::vector<fs::path> BinoutPieces(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path.string(), 0, "cannot open: no such file");
  const std::string name = path.filename().string();
  const bool numbered = name.size() > 4 && std::all_of(name.end() - 4, name.end(), [](char c) {
                          return std::isdigit(static_cast<unsigned char>(c)) != 0;
                        });
  if (!numbered) return {path};
  const std::string stem = name.substr(0, name.size() - 4);
  std::vector<fs::path> pieces;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int k = 0; k < 10000; ++k) {
    char digits[16];  // room for any int, so that the compiler sees no truncation
    std::snprintf(digits, sizeof digits, "%04d", k);
    const fs::path p = dir / (stem + digits);
    if (!fs::is_regular_file(p, ec)) break;
    pieces.push_back(p);
  }
  // binout0003 given alone, without a 0000 beside it: that file.
  if (std::find(pieces.begin(), pieces.end(), path) == pieces.end() &&
      std::find(pieces.begin(), pieces.end(), dir / name) == pieces.end())
    return {path};
  return pieces;
}

bool LooksLikeBinout(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char h[8] = {};
  if (!in.read(h, 8)) return false;
  auto ok = [](char c) { return c == 1 || c == 2 || c == 4 || c == 8; };
  return h[0] == 8 && ok(h[1]) && ok(h[2]) && ok(h[3]) && ok(h[4]) && (h[5] == 0 || h[5] == 1) &&
         h[6] == 0;
}

LsDynaHistory ReadBinout(const fs::path& path) {
  const std::vector<LsdaFile> files = OpenPieces(path);
  LsDynaHistory h;
  Part nodes, bodies;
  for (const LsdaFile& f : files) {
    Join(&nodes, ReadNodes(f), &Part::nodes, f.name(), "nodout");
    Join(&bodies, ReadBodies(f), &Part::bodies, f.name(), "rbdout");
    for (const char* meta : {"/nodout/metadata", "/rbdout/metadata"}) {
      if (h.title.empty() && f.Find(meta, "title")) h.title = Trimmed(f.Text(meta, "title"));
      if (h.version.empty() && f.Find(meta, "version"))
        h.version = Trimmed(f.Text(meta, "version"));
      if (h.date.empty() && f.Find(meta, "date")) h.date = Trimmed(f.Text(meta, "date"));
    }
  }
  h.node_times = std::move(nodes.times);
  h.nodes = std::move(nodes.nodes);
  h.body_times = std::move(bodies.times);
  h.bodies = std::move(bodies.bodies);
  if (h.nodes.empty() && h.bodies.empty())
    throw Error(path.string(), 0,
                "this binout has no nodout or rbdout branch (crashreel info lists what it has)");
  return h;
}

BinoutContents ReadBinoutContents(const fs::path& path) {
  BinoutContents c;
  c.pieces = BinoutPieces(path);
  std::map<std::string, BinoutBranch> branches;
  std::map<std::string, std::set<std::string>> state_names;
  std::map<std::string, std::set<std::int64_t>> ids;
  std::vector<std::string> order;
  for (const fs::path& p : c.pieces) {
    std::error_code ec;
    c.bytes += fs::file_size(p, ec);
    const LsdaFile f = LsdaFile::Open(p);
    for (const auto& [dir, vars] : f.directories()) {
      const std::size_t slash = dir.find('/', 1);
      const std::string top =
          dir.substr(1, slash == std::string::npos ? std::string::npos : slash - 1);
      if (top.empty()) continue;
      if (!branches.count(top)) order.push_back(top);
      BinoutBranch& b = branches[top];
      b.name = top;
      const bool meta = dir.size() >= 9 && dir.compare(dir.size() - 9, 9, "/metadata") == 0;
      if (meta) {
        if (vars.count("ids") && vars.at("ids").type != LsdaType::kR4 &&
            vars.at("ids").type != LsdaType::kR8)
          for (std::int64_t id : f.Integers(dir, "ids")) ids[top].insert(id);
        if (b.legend.empty() && vars.count("legend") && vars.count("legend_ids"))
          for (const auto& [id, title] : Legend(f, dir)) b.legend.push_back(title);
        if (c.title.empty() && vars.count("title")) c.title = Trimmed(f.Text(dir, "title"));
        if (c.version.empty() && vars.count("version")) c.version = Trimmed(f.Text(dir, "version"));
        if (c.date.empty() && vars.count("date")) c.date = Trimmed(f.Text(dir, "date"));
      } else if (vars.count("time")) {
        const double t = StateTime(f, dir);
        // Per state name: /rwforc/forces/d000001 and /rwforc/wall/d000001 are one state.
        if (state_names[top].insert(dir.substr(dir.rfind('/'))).second) {
          if (b.states == 0 || t < b.first) b.first = t;
          if (b.states == 0 || t > b.last) b.last = t;
          ++b.states;
        }
        if (b.variables.empty())
          for (const auto& [name, v] : vars) b.variables.push_back(name);
      }
    }
  }
  std::sort(order.begin(), order.end());
  for (const std::string& name : order) {
    branches[name].ids = ids[name].size();
    c.branches.push_back(branches[name]);
  }
  return c;
}

std::vector<std::string> FormatBinout(const LsDynaHistory& h, const BinoutLayout& layout) {
  const LsdaType real = layout.double_coordinates ? LsdaType::kR8 : LsdaType::kR4;
  std::vector<std::string> out;
  const auto pieces = static_cast<std::size_t>(std::max(1, layout.pieces));
  for (std::size_t piece = 0; piece < pieces; ++piece) {
    LsdaWriter w({layout.length_size, layout.offset_size, layout.little_endian});
    auto mine = [&](std::size_t i) { return i % pieces == piece; };
    auto metadata = [&](const std::string& branch, const auto& items) {
      w.Cd("/" + branch + "/metadata");
      w.WriteText("title", h.title);
      w.WriteText("version", h.version);
      w.WriteText("date", h.date);
      std::vector<std::int64_t> ids, legend_ids;
      std::string legend;
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (!mine(i)) continue;
        ids.push_back(items[i].id);
        if (!items[i].legend.empty()) {
          legend_ids.push_back(items[i].id);
          std::string title = items[i].legend.substr(0, 80);
          title.resize(80, ' ');
          legend += title;
        }
      }
      w.WriteInts("ids", ids, LsdaType::kI8);
      if (!legend_ids.empty()) {
        w.WriteText("legend", legend);
        w.WriteInts("legend_ids", legend_ids, LsdaType::kI8);
      }
    };
    if (!h.nodes.empty()) metadata("nodout", h.nodes);
    if (!h.bodies.empty()) metadata("rbdout", h.bodies);
    w.Flush();
    const std::size_t states = std::max(h.nodes.empty() ? 0 : h.node_times.size(),
                                        h.bodies.empty() ? 0 : h.body_times.size());
    for (std::size_t k = 0; k < states; ++k) {
      char dir[32];
      std::snprintf(dir, sizeof dir, "d%06zu", k + 1);
      if (!h.nodes.empty() && k < h.node_times.size()) {
        w.Cd(std::string("/nodout/") + dir);
        w.WriteReals("time", {h.node_times[k]}, LsdaType::kR8);
        w.WriteInts("cycle", {static_cast<std::int64_t>(k + 1)});
        for (int c = 0; c < 3; ++c) {
          std::vector<double> v;
          for (std::size_t i = 0; i < h.nodes.size(); ++i)
            if (mine(i)) v.push_back(h.nodes[i].position[k][c]);
          w.WriteReals(std::string(1, static_cast<char>('x' + c)) + "_coordinate", v, real);
        }
      }
      if (!h.bodies.empty() && k < h.body_times.size()) {
        // Relative, as LS-DYNA writes its state directories after the first.
        const bool relative = k > 0 && h.nodes.empty();
        w.Cd(relative ? std::string("../") + dir : std::string("/rbdout/") + dir);
        w.WriteReals("time", {h.body_times[k]}, real);
        for (int c = 0; c < 3; ++c) {
          std::vector<double> v;
          for (std::size_t i = 0; i < h.bodies.size(); ++i)
            if (mine(i)) v.push_back(h.bodies[i].position[k][c]);
          w.WriteReals(std::string("global_") + static_cast<char>('x' + c), v, real);
        }
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            std::vector<double> v;
            for (std::size_t i = 0; i < h.bodies.size(); ++i)
              if (mine(i)) v.push_back(h.bodies[i].rows[k](r, c));
            w.WriteReals("dircos_" + std::to_string(r + 1) + std::to_string(c + 1), v, real);
          }
      }
      w.Flush();
    }
    out.push_back(w.Bytes());
  }
  return out;
}

}  // namespace crashreel
