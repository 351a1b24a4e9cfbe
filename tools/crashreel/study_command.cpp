#include "tools/crashreel/study_command.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "io/json.hpp"
#include "io/output_file.hpp"
#include "io/png.hpp"
#include "io/scene.hpp"
#include "io/sim_config.hpp"
#include "io/study.hpp"
#include "io/text.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "render/contact_sheet.hpp"
#include "render/plot.hpp"
#include "sim/kinematics/error.hpp"
#include "tools/crashreel/cli.hpp"
#include "tools/crashreel/movie.hpp"
#include "tools/crashreel/simulate_command.hpp"

extern char** environ;

namespace crashreel::cli {
namespace {

namespace fs = std::filesystem;

fs::path VariantDir(const fs::path& dir, int k) { return dir / "variants" / std::to_string(k); }

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A variant is finished when its folder holds a status and the config it would run now.
bool Finished(const fs::path& dir, int k, const std::string& config) {
  std::error_code ec;
  const fs::path v = VariantDir(dir, k);
  return fs::exists(v / "status.json", ec) && fs::exists(v / "config.yaml", ec) &&
         Slurp(v / "config.yaml") == config;
}

DocValue ValueOf(const std::string& text) {
  if (const auto v = ParseDouble(text); v && std::isfinite(*v)) return *v;
  return text;
}

DocValue Parameters(const StudySpec& spec, const StudyVariant& v) {
  DocValue p = DocValue::Object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    p.Set(spec.parameters[k].path, ValueOf(v.values[k]));
  return p;
}

std::string Label(const StudySpec& spec, const StudyVariant& v) {
  std::string s;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    s += (s.empty() ? "" : ", ") + spec.parameters[k].path + " = " + v.values[k];
  return s;
}

void WriteFile(const fs::path& path, std::string_view bytes) {
  OutputFile f(path);
  {
    std::ofstream o(f.temp_path(), std::ios::binary);
    o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!o) throw Error(path.string(), 0, "cannot write");
  }
  f.Commit();
}

// The still's instant in a run (nullopt: the run has no such instant, e.g. no head strike).
std::optional<double> StillTime(const StudyStill& still, const dynamics::RunResult& r) {
  switch (still.kind) {
    case StudyStill::Kind::kHeadStrike:
      if (!r.head_strike.happened) return std::nullopt;
      return r.head_strike.time;
    case StudyStill::Kind::kMaxExcursion:
      return HeadExcursionTime(r);
    case StudyStill::Kind::kTime:
      return still.time;
  }
  return std::nullopt;
}

// Runs one variant into a staging folder and renames it into place (status.json last).
void RunVariant(const StudySpec& spec, const StudyVariant& v, const fs::path& dir,
                const fs::path& assets) {
  const fs::path final_dir = VariantDir(dir, v.index);
  const fs::path stage =
      dir / "variants" / ("." + std::to_string(v.index) + ".partial-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(stage, ec);
  fs::create_directories(stage, ec);
  if (ec) throw Error(stage.string(), 0, "cannot create the variant's folder: " + ec.message());
  struct Cleanup {
    fs::path p;
    bool done = false;
    ~Cleanup() {
      std::error_code e;
      if (!done) fs::remove_all(p, e);
    }
  } cleanup{stage};
  const std::string config = VariantConfig(spec, v);
  WriteFile(stage / "config.yaml", config);
  // Messages name the config relative to the study folder: the tables read the same wherever
  // the folder is.
  const std::string config_name =
      (fs::path("variants") / std::to_string(v.index) / "config.yaml").string();
  DocValue status = DocValue::Object();
  status.Set("variant", v.index).Set("parameters", Parameters(spec, v));
  DocValue notes = DocValue::Array();
  try {
    const SimConfigFile file = ParseSimConfig(config, config_name);
    const std::string title = (spec.title.empty() ? spec.file.stem().string() : spec.title) +
                              ", variant " + std::to_string(v.index) + ": " + Label(spec, v);
    RunSummary summary;
    const dynamics::RunResult r =
        WriteRun(file.config, title, config_name, stage, assets, false, &summary);
    for (const std::string& w : summary.warnings) notes.Add(w);
    if (!spec.stills.empty() || spec.movies) {
      SceneSpec scene_spec = LoadScene(stage / "scene.yaml");
      if (spec.movies) {
        const pipeline::LoadedScene scene = pipeline::LoadSceneFiles(scene_spec);
        const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
        std::ostringstream quiet;
        // One drawer: the variants run side by side, one process per core.
        RenderMovie(scene, setup, scene.timeline(), (stage / "movie.mp4").string(),
                    (final_dir / "movie.mp4").string(), quiet, false, 1);
      }
      if (!spec.stills.empty()) {
        // Small stills show the view alone (the plot panel is for movies).
        scene_spec.panel.reset();
        scene_spec.output.width = spec.still_width;
        scene_spec.output.height = spec.still_height;
        const pipeline::LoadedScene scene = pipeline::LoadSceneFiles(scene_spec);
        const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
        pipeline::FrameRenderer renderer(setup);
        fs::create_directories(stage / "stills", ec);
        for (const StudyStill& still : spec.stills) {
          if (g_interrupted) throw Interrupted(dir.string());
          const auto t = StillTime(still, r);
          if (!t) {
            notes.Add("no " + still.name + " in this run: no still " + still.name);
            continue;
          }
          const double at = std::clamp(*t, scene.range.start, scene.range.end);
          Image image;
          renderer.Draw(at,
                        static_cast<std::int64_t>(std::llround(
                            (at - scene.range.start) * scene.timeline().frames_per_second_of_sim)),
                        &image);
          WritePng(stage / "stills" / (still.name + ".png"), image);
        }
      }
    }
    status.Set("status", "ok").Set("message", "");
  } catch (const Interrupted&) {
    throw;
  } catch (const Error& e) {
    status.Set("status", "failed").Set("message", e.what());
  }
  status.Set("notes", notes);
  if (g_interrupted) throw Interrupted(dir.string());
  WriteFile(stage / "status.json", WriteJson(status));
  fs::remove_all(final_dir, ec);
  fs::rename(stage, final_dir, ec);
  if (ec) throw Error(final_dir.string(), 0, "cannot move the variant into place: " + ec.message());
  cleanup.done = true;
}

// A failure the variant's process could not record itself (it crashed or was killed).
void RecordCrash(const StudySpec& spec, const StudyVariant& v, const fs::path& dir,
                 const std::string& config, const std::string& message) {
  const fs::path stage = dir / "variants" / ("." + std::to_string(v.index) + ".crash");
  std::error_code ec;
  fs::remove_all(stage, ec);
  fs::create_directories(stage, ec);
  WriteFile(stage / "config.yaml", config);
  DocValue status = DocValue::Object();
  status.Set("variant", v.index)
      .Set("parameters", Parameters(spec, v))
      .Set("status", "failed")
      .Set("message", message)
      .Set("notes", DocValue::Array());
  WriteFile(stage / "status.json", WriteJson(status));
  fs::remove_all(VariantDir(dir, v.index), ec);
  fs::rename(stage, VariantDir(dir, v.index), ec);
}

std::string Clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  return buffer;
}

fs::path Program() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this program's file (/proc/self/exe): " + ec.message());
  // Started by the launcher (tools/crashreel/launcher): the tasks go through it too, for its
  // malloc tunable.
  if (self.filename() == "crashreel-main") {
    const fs::path launcher = self.parent_path() / "crashreel";
    if (fs::exists(launcher, ec)) return launcher;
  }
  return self;
}

struct Child {
  int index;
  std::chrono::steady_clock::time_point started;
};

// Runs the variants `todo` in up to `jobs` child processes (forks of this one).
void RunLocal(const StudySpec& spec, const std::vector<StudyVariant>& variants,
              const std::vector<std::string>& configs, const std::vector<int>& todo,
              const fs::path& dir, const fs::path& assets, int jobs, bool progress, int skipped) {
  std::map<pid_t, Child> running;
  std::size_t next = 0, done = 0;
  int failed = 0;
  const auto started = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2) != 0;
  // On a terminal one line redrawn; elsewhere (a log) a line per finished variant.
  auto report = [&](bool finished) {
    if (!progress || (!tty && !finished)) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::size_t total = todo.size();
    std::string eta = "--:--";
    if (done > 0)
      eta = Clock(elapsed / static_cast<double>(done) * static_cast<double>(total - done));
    char line[256];
    std::snprintf(line, sizeof line,
                  "study: %zu/%zu variants done (%d failed%s), %d running, %s elapsed, ETA %s",
                  done, total, failed,
                  skipped ? (", " + std::to_string(skipped) + " finished before").c_str() : "",
                  static_cast<int>(running.size()), Clock(elapsed).c_str(), eta.c_str());
    std::fprintf(stderr, tty ? "\r%s\x1b[K" : "%s\n", line);
    if (tty && done == total) std::fprintf(stderr, "\n");
  };
  auto stop_all = [&] {
    for (const auto& [pid, child] : running) ::kill(pid, SIGTERM);
    for (const auto& [pid, child] : running) {
      int st = 0;
      while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      std::error_code ec;
      fs::remove(dir / "variants" / ("." + std::to_string(child.index) + ".log"), ec);
    }
    running.clear();
  };
  while (next < todo.size() || !running.empty()) {
    if (g_interrupted) {
      stop_all();
      if (progress && tty) std::fprintf(stderr, "\n");
      throw Interrupted(dir.string());
    }
    if (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const int k = todo[next++];
      const std::string log = (dir / "variants" / ("." + std::to_string(k) + ".log")).string();
      // A forked copy of this process runs the variant: no exec, so no second start-up of the
      // program and its libraries (about 190 ms of CPU each here, measured with
      // `crashreel --version`). This process has no other threads when it forks.
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid < 0) {
        const int e = errno;
        stop_all();
        throw Error("cannot start a variant's process: " + std::string(std::strerror(e)));
      }
      if (pid == 0) {
        const int null_fd = ::open("/dev/null", O_RDWR);
        const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (null_fd >= 0) ::dup2(null_fd, 0), ::dup2(null_fd, 1);
        if (log_fd >= 0) ::dup2(log_fd, 2);
        int code = 0;
        try {
          RunVariant(spec, variants[static_cast<std::size_t>(k)], dir, assets);
        } catch (const Interrupted&) {
          code = 128 + g_interrupted.load();
        } catch (const Error& e) {
          std::fprintf(stderr, "crashreel: %s\n", e.what());
          code = 1;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "crashreel: internal error: %s\n", e.what());
          code = 2;
        }
        std::fflush(nullptr);
        ::_exit(code);
      }
      running[pid] = {k, std::chrono::steady_clock::now()};
      report(false);
      continue;
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int k = it->second.index;
    running.erase(it);
    const fs::path log = dir / "variants" / ("." + std::to_string(k) + ".log");
    if (g_interrupted) {  // stopped by the interrupt: nothing recorded, a rerun resumes
      std::error_code ec;
      fs::remove(log, ec);
      continue;
    }
    if (!Finished(dir, k, configs[static_cast<std::size_t>(k)])) {
      std::string text = Slurp(log);
      while (!text.empty() && text.back() == '\n') text.pop_back();
      std::string message =
          WIFSIGNALED(st) ? "the variant's process ended by signal " + std::to_string(WTERMSIG(st))
                          : "the variant's process ended with code " +
                                std::to_string(WEXITSTATUS(st)) + " without a status";
      if (!text.empty()) message += ": " + text.substr(text.rfind('\n') + 1);
      RecordCrash(spec, variants[static_cast<std::size_t>(k)], dir,
                  configs[static_cast<std::size_t>(k)], message);
    }
    std::error_code ec;
    fs::remove(log, ec);
    const std::string status = Slurp(VariantDir(dir, k) / "status.json");
    if (status.find("\"failed\"") != std::string::npos) ++failed;
    ++done;
    report(true);
  }
}

struct Row {
  std::string status = "not run", message;
  std::vector<DocValue> results;
};

std::string CsvNumber(const DocValue& v) {
  if (v.type() == DocValue::Type::kBool) return v.AsBool() ? "true" : "false";
  if (v.type() != DocValue::Type::kNumber) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v.AsNumber());
  return buffer;
}

std::optional<double> Numeric(const DocValue& v) {
  if (v.type() == DocValue::Type::kBool) return v.AsBool() ? 1.0 : 0.0;
  if (v.type() == DocValue::Type::kNumber && std::isfinite(v.AsNumber())) return v.AsNumber();
  return std::nullopt;
}

std::string FileWord(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-' &&
        c != '+')
      c = '_';
  return s;
}

// The tables, plots and contact sheet from the variant folders as they are.
void Collect(const StudySpec& spec, const std::vector<StudyVariant>& variants, const fs::path& dir,
             std::ostream& out) {
  std::vector<Row> rows(variants.size());
  int ok = 0, failed = 0, missing = 0;
  for (const StudyVariant& v : variants) {
    Row& row = rows[static_cast<std::size_t>(v.index)];
    row.results.assign(spec.results.size(), nullptr);
    const fs::path vd = VariantDir(dir, v.index);
    std::error_code ec;
    if (!fs::exists(vd / "status.json", ec) ||
        Slurp(vd / "config.yaml") != VariantConfig(spec, v)) {
      ++missing;
      continue;
    }
    const DocValue status = ParseJson(Slurp(vd / "status.json"), (vd / "status.json").string());
    const DocValue* s = status.Find("status");
    const DocValue* m = status.Find("message");
    row.status = s && s->type() == DocValue::Type::kString ? s->AsString() : "failed";
    row.message = m && m->type() == DocValue::Type::kString ? m->AsString() : "";
    if (row.status != "ok") {
      ++failed;
      continue;
    }
    ++ok;
    const DocValue summary = ParseJson(Slurp(vd / "summary.json"), (vd / "summary.json").string());
    for (std::size_t r = 0; r < spec.results.size(); ++r)
      row.results[r] = SummaryFigure(summary, spec.results[r]);
  }
  // study.csv: one row per variant, the columns' units are in the figures' names.
  std::string csv = "variant";
  for (const StudyParameter& p : spec.parameters) csv += "," + CsvField(p.path);
  for (const std::string& r : spec.results) csv += "," + CsvField(r);
  csv += ",status,message\n";
  DocValue list = DocValue::Array();
  for (const StudyVariant& v : variants) {
    const Row& row = rows[static_cast<std::size_t>(v.index)];
    csv += std::to_string(v.index);
    for (const std::string& value : v.values) csv += "," + CsvField(value);
    DocValue results = DocValue::Object();
    for (std::size_t r = 0; r < spec.results.size(); ++r) {
      csv += "," + CsvNumber(row.results[r]);
      results.Set(spec.results[r], row.results[r]);
    }
    csv += "," + CsvField(row.status) + "," + CsvField(row.message) + "\n";
    list.Add(DocValue::Object()
                 .Set("variant", v.index)
                 .Set("parameters", Parameters(spec, v))
                 .Set("results", results)
                 .Set("status", row.status)
                 .Set("message", row.message));
  }
  DocValue paths = DocValue::Array(), figures = DocValue::Array();
  for (const StudyParameter& p : spec.parameters) paths.Add(p.path);
  for (const std::string& r : spec.results) figures.Add(r);
  const DocValue json = DocValue::Object()
                            .Set("title", spec.title)
                            .Set("study", fs::absolute(spec.file).lexically_normal().string())
                            .Set("base", fs::absolute(spec.base).lexically_normal().string())
                            .Set("combine", spec.zip ? "zip" : "grid")
                            .Set("parameters", paths)
                            .Set("results", figures)
                            .Set("variants", list);
  WriteFile(dir / "study.csv", csv);
  WriteFile(dir / "study.json", WriteJson(json));
  out << "crashreel study: " << variants.size() << " variants, " << ok << " ok, " << failed
      << " failed" << (missing ? ", " + std::to_string(missing) + " not run" : "") << " -> "
      << (dir / "study.csv").string() << ", " << (dir / "study.json").string() << "\n";

  // Plots: each figure against its parameter; one series per combination of the other
  // parameters; several figures as panels stacked on one x axis, or a second figure on a right
  // y axis (`right:`, as the seed's figures 15-19 plot HIC and deflection).
  if (!spec.plots.empty()) {
    std::error_code ec;
    fs::create_directories(dir / "plots", ec);
  }
  for (const StudyPlot& sp : spec.plots) {
    std::size_t px = 0;
    while (spec.parameters[px].path != sp.x) ++px;
    std::vector<render::Plot> panels;
    std::vector<std::string> plotted = sp.y;
    if (!sp.right.empty()) plotted.push_back(sp.right);
    for (const std::string& y : plotted) {
      const std::size_t ry = static_cast<std::size_t>(
          std::find(spec.results.begin(), spec.results.end(), y) - spec.results.begin());
      render::Plot plot;
      plot.title = panels.empty() ? (sp.title.empty() ? y + " against " + sp.x : sp.title) : "";
      plot.y_label = y;
      plot.x_label = sp.x;
      plot.x_scale = 1;
      // The x axis spans the parameter's values, with or without a figure at each.
      for (const std::string& value : spec.parameters[px].values)
        if (const auto x = ParseDouble(value)) {
          plot.t_min = std::min(plot.t_min.value_or(*x), *x);
          plot.t_max = std::max(plot.t_max.value_or(*x), *x);
        }
      std::map<std::string, std::size_t> group_of;
      std::vector<std::string> without;  // the x values of variants without this figure
      for (const StudyVariant& v : variants) {
        const Row& row = rows[static_cast<std::size_t>(v.index)];
        const auto x = ParseDouble(v.values[px]);
        const auto value = Numeric(row.results[ry]);
        if (!value && std::find(without.begin(), without.end(), v.values[px]) == without.end())
          without.push_back(v.values[px]);
        if (row.status != "ok" || !x || !value) continue;
        std::string group;
        if (!spec.zip)
          for (std::size_t k = 0; k < spec.parameters.size(); ++k)
            if (k != px)
              group += (group.empty() ? "" : ", ") + spec.parameters[k].path + " = " + v.values[k];
        auto [it, inserted] = group_of.try_emplace(group, plot.series.size());
        if (inserted) plot.series.push_back({group.empty() ? y : group, {}, {}, {}, false});
        plot.series[it->second].t.push_back(*x);
        plot.series[it->second].y.push_back(*value);
      }
      for (render::PlotSeries& s : plot.series) {
        std::vector<std::size_t> order(s.t.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](auto a, auto b) { return s.t[a] < s.t[b]; });
        render::PlotSeries sorted = s;
        for (std::size_t i = 0; i < order.size(); ++i) {
          sorted.t[i] = s.t[order[i]];
          sorted.y[i] = s.y[order[i]];
        }
        s = sorted;
      }
      if (plot.series.empty())
        plot.notes.push_back("no variant has this figure");
      else if (!without.empty()) {
        std::string shown;
        for (std::size_t i = 0; i < without.size() && i < 8; ++i)
          shown += (i ? ", " : "") + without[i];
        if (without.size() > 8) shown += ", ...";
        plot.notes.push_back("none at " + sp.x.substr(sp.x.rfind('.') + 1) + " = " + shown);
      }
      if (plot.series.size() == 1) plot.legend = false;
      panels.push_back(std::move(plot));
    }
    if (!sp.right.empty()) {
      render::Plot& left = panels[0];
      render::Plot& right = panels[1];
      const auto name_series = [](render::Plot& plot, const std::string& figure,
                                  const std::string& suffix) {
        for (render::PlotSeries& series : plot.series)
          series.label = (series.label == figure ? figure : series.label + ": " + figure) + suffix;
      };
      name_series(left, sp.y[0], "");
      name_series(right, sp.right, " (right axis)");
      if (sp.title.empty()) left.title = sp.y[0] + " and " + sp.right + " against " + sp.x;
      for (std::string& note : left.notes) note = sp.y[0] + ": " + note;
      left.right_series = std::move(right.series);
      left.right_label = right.y_label;
      for (const std::string& note : right.notes) left.notes.push_back(sp.right + ": " + note);
      left.legend = true;
      panels.pop_back();
    }
    std::string name;
    for (const std::string& y : plotted) name += (name.empty() ? "" : "+") + y;
    name = FileWord(name + "-vs-" + sp.x);
    const double width = 720, height = 60 + 260 * static_cast<double>(panels.size());
    WriteFile(dir / "plots" / (name + ".png"),
              render::PlotDocument(panels, width, height, render::PlotFormat::kPng));
    WriteFile(dir / "plots" / (name + ".svg"),
              render::PlotDocument(panels, width, height, render::PlotFormat::kSvg));
    out << "  plot " << (dir / "plots" / (name + ".png")).string() << " (.svg)\n";
  }

  // The contact sheet: a tile per variant from its still, labelled with its parameters.
  if (!spec.stills.empty()) {
    const StudyStill& still = spec.stills[static_cast<std::size_t>(spec.contact_sheet)];
    std::vector<Image> images(variants.size());
    std::vector<render::SheetTile> tiles;
    for (const StudyVariant& v : variants) {
      const Row& row = rows[static_cast<std::size_t>(v.index)];
      const fs::path png = VariantDir(dir, v.index) / "stills" / (still.name + ".png");
      std::error_code ec;
      render::SheetTile tile;
      if (row.status == "ok" && fs::exists(png, ec)) {
        images[static_cast<std::size_t>(v.index)] = ReadPng(png);
        tile.image = &images[static_cast<std::size_t>(v.index)];
      }
      tile.lines.push_back("#" + std::to_string(v.index) +
                           (row.status == "ok" ? "" : " (" + row.status + ")"));
      for (std::size_t k = 0; k < spec.parameters.size(); ++k)
        tile.lines.push_back(spec.parameters[k].path + " = " + v.values[k]);
      tiles.push_back(std::move(tile));
    }
    render::SheetStyle style;
    style.tile_width = spec.still_width;
    style.picture_height = spec.still_height;
    style.columns = std::min(
        4, std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(tiles.size()))))));
    style.font = std::max(10.0, spec.still_width / 32.0);
    WritePng(dir / "contact-sheet.png", render::ContactSheet(tiles, style));
    out << "  contact sheet " << (dir / "contact-sheet.png").string() << " (" << still.name
        << ")\n";
  }
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `sbatch args...` and returns its standard output (the job id with --parsable).
std::string Sbatch(const std::vector<std::string>& args) {
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw Error("cannot run sbatch: " + std::string(std::strerror(errno)));
  std::vector<std::string> all = {"sbatch"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (const std::string& s : all) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "sbatch", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    throw Error("cannot run sbatch (is Slurm installed here?): " + std::string(std::strerror(rc)));
  }
  std::string output;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fd[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fd[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    throw Error("sbatch failed (exit " + std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1) +
                "); its messages are above");
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  return output;
}

}  // namespace

std::vector<Flag> StudyFlags() {
  return {{"--output", true},      {"-j", true},
          {"--jobs", true},        {"--quiet", false},
          {"--collect", false},    {"--task", true},
          {"--chunk", true},       {"--slurm", false},
          {"--dry-run", false},    {"--partition", true},
          {"--time", true},        {"--mem", true},
          {"--account", true},     {"--max-running", true},
          {"--sbatch", true, true}};
}

SlurmScripts MakeSlurmScripts(const SlurmOptions& o) {
  SlurmScripts s;
  s.tasks = (o.variants + o.chunk - 1) / o.chunk;
  auto common = [&](std::string& text, const std::string& name) {
    text += "#!/bin/sh\n";
    text += "#SBATCH --job-name=" + name + "\n";
    if (!o.partition.empty()) text += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.account.empty()) text += "#SBATCH --account=" + o.account + "\n";
    for (const std::string& e : o.extra) text += "#SBATCH " + e + "\n";
  };
  const std::string logs = (o.dir / "slurm").string();
  common(s.array, "crashreel-study");
  s.array += "#SBATCH --array=0-" + std::to_string(std::max(0, s.tasks - 1)) +
             (o.max_running > 0 ? "%" + std::to_string(o.max_running) : "") + "\n";
  s.array += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!o.time.empty()) s.array += "#SBATCH --time=" + o.time + "\n";
  if (!o.memory.empty()) s.array += "#SBATCH --mem=" + o.memory + "\n";
  s.array += "#SBATCH --output=" + logs + "/task-%a.log\n";
  s.array += "# crashreel study: " + std::to_string(o.variants) + " variants, " +
             std::to_string(o.chunk) + " per task; each task writes only its variants' folders\n";
  s.array += "exec " + Quote(o.program.string()) + " study " + Quote(o.study.string()) + " -o " +
             Quote(o.dir.string()) + " --task \"$SLURM_ARRAY_TASK_ID\" --chunk " +
             std::to_string(o.chunk) + " --quiet\n";
  common(s.collect, "crashreel-study-collect");
  s.collect += "#SBATCH --ntasks=1\n";
  if (!o.memory.empty()) s.collect += "#SBATCH --mem=" + o.memory + "\n";
  s.collect += "#SBATCH --output=" + logs + "/collect.log\n";
  s.collect += "# submitted with --dependency=afterany:<the array's job id>\n";
  s.collect += "exec " + Quote(o.program.string()) + " study " + Quote(o.study.string()) + " -o " +
               Quote(o.dir.string()) + " --collect --quiet\n";
  return s;
}

int StudyCommand(const Arguments& a, std::ostream& out, std::ostream& err, const fs::path& assets) {
  (void)err;
  if (a.positional.size() != 1) throw UsageError("study needs one STUDY.yaml");
  const auto* output = a.Value("--output");
  if (!output) throw UsageError("study needs -o DIR");
  if (a.Has("-j") && a.Has("--jobs")) throw UsageError("give -j or --jobs, not both");
  const fs::path study = a.positional[0];
  // The variants' own processes (--task) and --collect take the study as checked when it
  // started.
  const StudySpec spec =
      ReadStudy(study, SummaryFigures(), !a.Has("--task") && !a.Has("--collect"));
  const std::vector<StudyVariant> variants = ExpandStudy(spec);
  const fs::path dir = *output;
  const bool progress = !a.Has("--quiet");
  const int n = static_cast<int>(variants.size());
  const int chunk = a.Value("--chunk") ? ParseInt("--chunk", *a.Value("--chunk"), 1, n) : 1;
  const bool slurm = a.Has("--slurm");
  if (a.Has("--dry-run") && !slurm) throw UsageError("--dry-run goes with --slurm");
  for (const char* f : {"--partition", "--time", "--mem", "--account", "--max-running", "--sbatch"})
    if (a.Has(f) && !slurm) throw UsageError(std::string(f) + " goes with --slurm");
  if (a.Has("--chunk") && !slurm && !a.Has("--task"))
    throw UsageError("--chunk goes with --slurm or --task");
  if (a.Has("--collect") && (a.Has("--task") || slurm))
    throw UsageError("--collect goes alone (not with --task or --slurm)");

  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::string* jobs_text = a.Value("-j") ? a.Value("-j") : a.Value("--jobs");
  const int jobs =
      jobs_text ? ParseInt(a.Value("-j") ? "-j" : "--jobs", *jobs_text, 1, 4096) : cores;
  const int tasks = (n + chunk - 1) / chunk;
  if (const auto* t = a.Value("--task")) (void)ParseInt("--task", *t, 0, tasks - 1);
  std::error_code ec;
  if (slurm) {
    SlurmOptions o;
    o.program = Program();
    o.study = fs::absolute(study).lexically_normal();
    o.dir = fs::absolute(dir).lexically_normal();
    o.variants = n;
    o.chunk = chunk;
    if (const auto* v = a.Value("--max-running"))
      o.max_running = ParseInt("--max-running", *v, 1, 1000000);
    if (const auto* v = a.Value("--partition")) o.partition = *v;
    if (const auto* v = a.Value("--time")) o.time = *v;
    if (const auto* v = a.Value("--mem")) o.memory = *v;
    if (const auto* v = a.Value("--account")) o.account = *v;
    if (a.repeated.count("--sbatch")) o.extra = a.repeated.at("--sbatch");
    for (const std::string* v : {&o.partition, &o.time, &o.memory, &o.account})
      if (v->find_first_of("\n\r") != std::string::npos)
        throw UsageError("Slurm options must be one line");
    for (const std::string& v : o.extra)
      if (v.find_first_of("\n\r") != std::string::npos || v.rfind("--", 0) != 0)
        throw UsageError("--sbatch takes one sbatch option (--name=value), got '" + v + "'");
    const SlurmScripts scripts = MakeSlurmScripts(o);
    if (a.Has("--dry-run")) {
      out << "# " << (o.dir / "slurm" / "array.sh").string() << "\n"
          << scripts.array << "\n# " << (o.dir / "slurm" / "collect.sh").string() << "\n"
          << scripts.collect << "\n# submitted as:\n"
          << "#   sbatch --parsable " << (o.dir / "slurm" / "array.sh").string() << "\n"
          << "#   sbatch --parsable --dependency=afterany:<array job id> "
          << (o.dir / "slurm" / "collect.sh").string() << "\n";
      return 0;
    }
    fs::create_directories(o.dir / "variants", ec);
    fs::create_directories(o.dir / "slurm", ec);
    if (ec) throw Error(o.dir.string(), 0, "cannot create the study folder: " + ec.message());
    WriteFile(o.dir / "slurm" / "array.sh", scripts.array);
    WriteFile(o.dir / "slurm" / "collect.sh", scripts.collect);
    const std::string array_id = Sbatch({"--parsable", (o.dir / "slurm" / "array.sh").string()});
    const std::string job = array_id.substr(0, array_id.find(';'));
    const std::string collect_id = Sbatch(
        {"--parsable", "--dependency=afterany:" + job, (o.dir / "slurm" / "collect.sh").string()});
    out << "crashreel study: " << n << " variants as Slurm job array " << job << " ("
        << scripts.tasks << " tasks), collect job " << collect_id.substr(0, collect_id.find(';'))
        << " -> " << o.dir.string() << "\n";
    return 0;
  }

  if (a.Has("--collect")) {
    if (!fs::is_directory(dir / "variants", ec))
      throw Error(dir.string(), 0, "not a study folder (no variants/ in it)");
    Collect(spec, variants, dir, out);
    return 0;
  }
  fs::create_directories(dir / "variants", ec);
  if (ec) throw Error(dir.string(), 0, "cannot create the study folder: " + ec.message());
  if (const auto* t = a.Value("--task")) {
    const int task = ParseInt("--task", *t, 0, tasks - 1);
    for (int k = task * chunk; k < std::min(n, (task + 1) * chunk); ++k) {
      if (Finished(dir, k, VariantConfig(spec, variants[static_cast<std::size_t>(k)]))) continue;
      RunVariant(spec, variants[static_cast<std::size_t>(k)], dir, assets);
    }
    return 0;
  }
  // Staging folders of an earlier study process that was killed.
  for (const auto& entry : fs::directory_iterator(dir / "variants", ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name[0] == '.') fs::remove_all(entry.path(), ec);
  }
  std::vector<std::string> configs;
  std::vector<int> todo;
  for (const StudyVariant& v : variants) {
    configs.push_back(VariantConfig(spec, v));
    if (!Finished(dir, v.index, configs.back())) todo.push_back(v.index);
  }
  const int skipped = n - static_cast<int>(todo.size());
  if (progress && skipped > 0)
    std::fprintf(stderr, "study: %d of %d variants finished before; running %zu\n", skipped, n,
                 todo.size());
  RunLocal(spec, variants, configs, todo, dir, assets, jobs, progress, skipped);
  Collect(spec, variants, dir, out);
  return 0;
}

}  // namespace crashreel::cli
