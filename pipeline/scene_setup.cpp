#include "pipeline/scene_setup.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include "io/geometry.hpp"
#include "io/lsdyna_deck.hpp"
#include "io/pose_csv.hpp"
#include "io/run_file.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/rigid_fit.hpp"

namespace crashreel::pipeline {
namespace {

// The scene's geometry files, read by threads of their own (two where there are two cores)
// while the poses load; taken in the order the scene asks for them, so that its warnings and
// its first error are those of reading them one by one. A 1080p still of the demo scene spends
// about half its time reading its 14 OBJ files.
class GeometryPrefetch {
 public:
  struct File {
    std::filesystem::path path;
    double metres_per_unit = 1;
  };
  explicit GeometryPrefetch(std::vector<File> files) : files_(std::move(files)) {
    slots_.resize(files_.size());
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t workers = std::min<std::size_t>(std::min(cores, 2u), files_.size());
    for (std::size_t i = 0; i < workers; ++i) threads_.emplace_back([this] { Work(); });
  }
  GeometryPrefetch(const GeometryPrefetch&) = delete;
  GeometryPrefetch& operator=(const GeometryPrefetch&) = delete;
  ~GeometryPrefetch() {
    stop_ = true;  // files not started are left (an error came first)
    for (std::thread& t : threads_) t.join();
  }

  /// The file's geometry, as LoadGeometry(path, metres_per_unit) gives it (rethrowing its error).
  LoadedGeometry Take(const std::filesystem::path& path, double metres_per_unit) {
    for (std::size_t i = 0; i < files_.size(); ++i) {
      if (files_[i].path != path || files_[i].metres_per_unit != metres_per_unit) continue;
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [&] { return slots_[i].done; });
      Slot& slot = slots_[i];
      if (slot.taken) break;  // asked for twice (with another scale): read it again
      slot.taken = true;
      if (slot.error) std::rethrow_exception(slot.error);
      return std::move(*slot.geometry);
    }
    return LoadGeometry(path, metres_per_unit);
  }

 private:
  struct Slot {
    bool done = false, taken = false;
    std::optional<LoadedGeometry> geometry;
    std::exception_ptr error;
  };
  void Work() {
    for (std::size_t i = next_++; i < files_.size() && !stop_; i = next_++) {
      Slot result;
      try {
        result.geometry = LoadGeometry(files_[i].path, files_[i].metres_per_unit);
      } catch (...) {
        result.error = std::current_exception();
      }
      result.done = true;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        slots_[i] = std::move(result);
      }
      ready_.notify_all();
    }
    // Files this worker leaves unread when stopped are never waited for (see ~GeometryPrefetch).
  }
  std::vector<File> files_;
  std::vector<Slot> slots_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::thread> threads_;
};

std::string Seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g s", t);
  return buffer;
}

// Per-axis scale (OpenSim's scale_factors); a mirroring scale turns the triangles inside out,
// so their winding is reversed to keep them facing out.
void ScaleMesh(const Eigen::Vector3d& scale, Mesh* mesh) {
  const Eigen::Vector3f s = scale.cast<float>();
  for (Eigen::Vector3f& p : mesh->positions) p = p.cwiseProduct(s);
  if (scale.prod() < 0)
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

// The node id of an LS-DYNA run's point track (its source ends in ": node ID", io/lsdyna.hpp).
std::optional<std::int64_t> NodeIdOf(const PointTrack& p) {
  const std::size_t at = p.source.rfind(": node ");
  if (at == std::string::npos) return std::nullopt;
  const std::string_view digits = std::string_view(p.source).substr(at + 7);
  std::int64_t id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return id;
}

// A keyword deck's parts in the run's motion: which segment moves each rigid part.
struct DeckParts {
  KeywordDeck deck;
  LsDynaUnits units;
  std::map<std::int64_t, std::string> segment_of_part;  ///< rigid parts with a rigid body
};

// Reads the deck and matches its rigid parts to the run's rigid bodies: LS-DYNA numbers a rigid
// part's rigid body by its part id, which LsDynaRun names rb<id> unless a legend titles it
// (then, as LS-DYNA titles it, by the part's heading).
DeckParts ReadDeckParts(const ModelSourceSpec& source, const PoseTrack& poses) {
  DeckParts d;
  d.deck = ReadKeywordDeck(source.file);
  d.units = *source.units;
  for (const DeckPart& part : d.deck.parts) {
    if (!part.rigid) continue;
    // A part merged into another rigid part (*CONSTRAINED_RIGID_BODIES) rides the main one's.
    const DeckPart* main = d.deck.FindPart(d.deck.RigidBodyOf(part.id));
    const DeckPart& p = main ? *main : part;
    const std::string by_id = "rb" + std::to_string(p.id);
    const std::string title(Trim(p.title));
    if (poses.Find(by_id))
      d.segment_of_part[part.id] = by_id;
    else if (!title.empty() && poses.Find(title))
      d.segment_of_part[part.id] = title;
  }
  return d;
}

// Each part a body: rigid parts on their rigid body's segment (placed by the inverse of its
// first pose, since the deck's nodes are where the body starts), the others deformable, their
// vertices on the nodes' tracks.
void AddDeckBodies(const DeckParts& d, const std::string& poses_file, LoadedScene* scene) {
  render::Model& model = scene->model;
  const std::string deck_file = d.deck.files.front();
  for (const std::string& w : d.deck.warnings) scene->warnings.push_back(w);
  // The nodal tracks: all of the run's when none are drawn, else the drawn ones and copies of
  // the others the deck needs.
  if (model.points.empty() && !scene->run.points.empty()) {
    model.points = std::move(scene->run.points);
    scene->run.points.clear();
    model.points_frame = render::Frame::kGround;  // LS-DYNA's nodes: the global frame
  }
  std::map<std::int64_t, std::uint32_t> track_of;
  for (std::size_t i = 0; i < model.points.size(); ++i)
    if (const auto id = NodeIdOf(model.points[i]))
      track_of.emplace(*id, static_cast<std::uint32_t>(i));
  std::map<std::int64_t, const PointTrack*> undrawn;
  for (const PointTrack& p : scene->run.points)
    if (const auto id = NodeIdOf(p)) undrawn.emplace(*id, &p);
  const Eigen::Vector3f palette[] = {{0.85f, 0.45f, 0.20f}, {0.30f, 0.55f, 0.80f},
                                     {0.45f, 0.70f, 0.35f}, {0.80f, 0.70f, 0.25f},
                                     {0.60f, 0.45f, 0.75f}, {0.80f, 0.35f, 0.45f}};
  std::size_t missing = 0, followed = 0, index = 0;
  std::vector<std::string> unmatched_rigid, empty;
  for (const DeckPart& part : d.deck.parts) {
    DeckPartMesh pm = PartMesh(d.deck, part.id, d.units.metres);
    const std::string name = Trim(part.title).empty() ? "part " + std::to_string(part.id)
                                                      : std::string(Trim(part.title));
    if (pm.mesh.triangles.empty()) {
      empty.push_back(std::to_string(part.id));
      continue;
    }
    const Eigen::Vector3f color = palette[index++ % std::size(palette)];
    GeometryInfo info{name,
                      deck_file,
                      "LS-DYNA part " + std::to_string(part.id) + (part.rigid ? ", rigid" : ""),
                      pm.mesh.triangles.size(),
                      pm.shells + pm.solid_faces,
                      0,
                      pm.mesh.positions.size(),
                      pm.mesh.Bounds()};
    scene->geometry.push_back(info);
    const auto seg = d.segment_of_part.find(part.id);
    if (seg != d.segment_of_part.end()) {
      const SegmentTrack* track = model.poses.Find(seg->second);
      scene->meshes.push_back(std::move(pm.mesh));
      model.bodies.push_back({name, scene->meshes.size() - 1, render::Anchor::kSegment, seg->second,
                              track->poses.front().Inverse(), color});
      continue;
    }
    if (part.rigid) unmatched_rigid.push_back(std::to_string(part.id) + " '" + name + "'");
    render::Deformable def;
    for (std::int64_t node : pm.vertex_node) {
      auto it = track_of.find(node);
      if (it == track_of.end()) {
        if (const auto u = undrawn.find(node); u != undrawn.end()) {
          model.points.push_back(*u->second);
          it = track_of.emplace(node, static_cast<std::uint32_t>(model.points.size() - 1)).first;
        }
      }
      if (it == track_of.end()) {
        ++missing;
        def.vertex_point.push_back(render::Deformable::kFixed);
      } else {
        ++followed;
        def.vertex_point.push_back(it->second);
      }
    }
    scene->meshes.push_back(std::move(pm.mesh));
    def.mesh = scene->meshes.size() - 1;
    const bool any = std::any_of(def.vertex_point.begin(), def.vertex_point.end(),
                                 [](std::uint32_t k) { return k != render::Deformable::kFixed; });
    if (any) model.deformables.push_back(std::move(def));
    model.bodies.push_back({name, scene->meshes.size() - 1,
                            model.points_frame == render::Frame::kGround ? render::Anchor::kGround
                                                                         : render::Anchor::kSled,
                            "", Pose{}, color});
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (!unmatched_rigid.empty())
    scene->warnings.push_back(deck_file + ": rigid part(s) " + list(unmatched_rigid) +
                              " have no rigid body in " + poses_file +
                              " (rb<part id> or the part's title); drawn from their nodes");
  if (missing > 0)
    scene->warnings.push_back(deck_file + ": " + std::to_string(missing) + " of " +
                              std::to_string(missing + followed) +
                              " nodes of deformable parts are not in " + poses_file +
                              "'s nodal output; they keep their deck positions");
  if (!empty.empty())
    scene->warnings.push_back(deck_file + ": part(s) " + list(empty) +
                              " have no shell or solid elements (not drawn)");
}

}  // namespace

std::int64_t Timeline::FrameCount() const {
  // The small epsilon keeps an end time that is an exact frame time from being lost to
  // rounding (0.2 s at 300 frames per simulated second is frame 60, not 59.999...).
  return static_cast<std::int64_t>(std::floor((end - start) * frames_per_second_of_sim + 1e-9)) + 1;
}

render::Frame LoadedScene::frame() const {
  return spec.view.ref == RefFrame::kGround ? render::Frame::kGround : render::Frame::kSled;
}

render::Style LoadedScene::style() const {
  render::Style s;
  s.background = spec.view.background;
  switch (spec.view.mode) {
    case ViewMode::kShaded:
      s.mode = render::Mode::kShaded;
      break;
    case ViewMode::kWireframe:
      s.mode = render::Mode::kWireframe;
      break;
    case ViewMode::kHiddenLine:
      s.mode = render::Mode::kHiddenLine;
      break;
  }
  return s;
}

Timeline LoadedScene::timeline() const {
  return {range.start, range.end, spec.output.fps * spec.output.slowdown};
}

double LoadedScene::SampleInterval() const {
  const SegmentTrack& track = model.poses.segments.at(model.poses.order.front());
  std::vector<double> steps;
  for (std::size_t i = 1; i < track.times.size(); ++i)
    steps.push_back(track.times[i] - track.times[i - 1]);
  if (steps.empty()) return 0;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

void RequireSegment(const PoseTrack& poses, const std::string& segment, const std::string& key,
                    const std::filesystem::path& file, int line) {
  if (poses.Find(segment)) return;
  const std::vector<std::string_view> names(poses.order.begin(), poses.order.end());
  throw Error(file.string(), line,
              key + ": the run has no segment '" + segment + "'" +
                  (names.empty() ? std::string(" (it holds no segment poses)")
                                 : "; " + OneOfMessage(key, segment, names)));
}

crashreel::Run ReadRunSource(const RunSourceSpec& source, const std::filesystem::path& scene_file,
                             const std::optional<std::filesystem::path>& model) {
  RunFileOptions o;
  o.format = source.format;
  o.map = source.map;
  o.seat = source.seat;
  o.object = source.object;
  o.units = source.units;
  o.model = model;
  try {
    return ReadRunFile(source.file, o);
  } catch (const Error& e) {
    if (e.file().empty()) throw Error(scene_file.string(), source.line, e.what());
    throw;
  }
}

LoadedScene LoadSceneFiles(const std::filesystem::path& scene_path) {
  return LoadSceneFiles(LoadScene(scene_path));
}

LoadedScene LoadSceneFiles(SceneSpec spec_in) {
  LoadedScene scene;
  scene.spec = std::move(spec_in);
  const SceneSpec& spec = scene.spec;
  render::Model& model = scene.model;
  // A model scene without poses shows the model's default pose.
  const bool default_pose = spec.model && spec.poses.file.empty();
  const std::string poses_file =
      default_pose ? spec.model->file.string() : spec.poses.file.string();
  RunSourceSpec poses = spec.poses;
  if (default_pose) {
    poses.file = spec.model->file;
    poses.format = "osim";
  }
  const bool deck = spec.model && IsKeywordDeckPath(spec.model->file);
  // Each distinct file once, in the order the scene asks for them.
  std::vector<GeometryPrefetch::File> files;
  auto want = [&](const std::filesystem::path& path, double metres_per_unit) {
    for (const auto& f : files)
      if (f.path == path && f.metres_per_unit == metres_per_unit) return;
    files.push_back({path, metres_per_unit});
  };
  for (const SegmentSpec& seg : spec.occupant.segments) want(seg.geometry, seg.metres_per_unit);
  for (const ObjectSpec& object : spec.objects) want(object.geometry, object.metres_per_unit);
  GeometryPrefetch prefetch(std::move(files));
  scene.run = ReadRunSource(poses, spec.file,
                            spec.model && !deck ? std::optional(spec.model->file) : std::nullopt);
  for (const std::string& w : spec.warnings) scene.warnings.push_back(w);
  for (const std::string& w : scene.run.warnings) scene.warnings.push_back(w);
  if (spec.points && spec.points->source) {
    // The points come from a second run file (a test's markers beside a simulation's poses).
    crashreel::Run markers = ReadRunSource(*spec.points->source, spec.file);
    for (const std::string& w : markers.warnings) scene.warnings.push_back(w);
    scene.run.points = std::move(markers.points);
  }

  // Segments posed from markers join (or replace) the run's own pose tracks.
  for (const MarkerSegmentSpec& m : spec.segments_from_markers) {
    MarkerSegmentOptions fit;
    fit.reference_time = m.reference_time;
    const SegmentTrack* own = scene.run.poses.Find(m.segment);
    if (m.reference_pose)
      fit.reference_pose = *m.reference_pose;
    else if (own && m.reference_time)
      fit.reference_pose = own->Sample(*m.reference_time);
    MarkerSegment fitted;
    try {
      if (own && !m.reference_pose && !m.reference_time) {
        // The run's pose at the markers' default reference instant: found by a first fit.
        const MarkerSegment first = SegmentFromMarkers(scene.run.points, m.segment, m.markers);
        fit.reference_time = first.reference_time;
        fit.reference_pose = own->Sample(first.reference_time);
      }
      fitted = SegmentFromMarkers(scene.run.points, m.segment, m.markers, fit);
    } catch (const Error& e) {
      throw Error(spec.file.string(), m.line, e.what());
    }
    char rms[64];
    std::snprintf(rms, sizeof rms, "%.1f mm RMS, %.1f mm at worst", fitted.rms * 1e3,
                  fitted.max_residual * 1e3);
    scene.notes.push_back("segment '" + m.segment + "' from " + std::to_string(m.markers.size()) +
                          " markers: " + rms + ", " + std::to_string(fitted.track.times.size()) +
                          " samples fitted");
    if (fitted.skipped > 0)
      scene.warnings.push_back(spec.file.string() + ":" + std::to_string(m.line) + ": segment '" +
                               m.segment + "': " + std::to_string(fitted.skipped) +
                               " samples with fewer than three usable markers skipped (poses "
                               "interpolated across " +
                               std::to_string(fitted.gaps.size()) + " gaps)");
    if (!own) scene.run.poses.order.push_back(m.segment);
    scene.run.poses.segments[m.segment] = std::move(fitted.track);
  }
  model.poses = scene.run.poses;
  if (spec.sled)
    model.sled = ReadSledCsv(*spec.sled);
  else
    model.sled = scene.run.sled;

  std::optional<DeckParts> deck_parts;
  if (deck) deck_parts = ReadDeckParts(*spec.model, model.poses);

  // Every model segment needs poses; poses of segments the model lacks are only a warning.
  std::set<std::string> modelled;
  if (deck_parts)
    for (const auto& [part, segment] : deck_parts->segment_of_part) modelled.insert(segment);
  for (const ObjectSpec& object : spec.objects)
    if (!object.segment.empty()) modelled.insert(object.segment);  // an object rides it
  for (const SegmentSpec& seg : spec.occupant.segments) {
    modelled.insert(seg.name);
    if (!model.poses.Find(seg.name))
      throw Error(spec.occupant.file.string(), seg.line,
                  "segment '" + seg.name + "' has no poses in " + poses_file);
  }
  for (const auto& name : model.poses.order)
    if (!modelled.count(name))
      scene.warnings.push_back(
          poses_file + ": segment '" + name + "' has poses but no geometry" +
          (spec.occupant.file.empty()
               ? std::string(deck ? " (no rigid part of the deck)" : " (the scene has no occupant)")
               : " in " + spec.occupant.file.string() + " (not drawn)"));

  // Points drawn as spheres: all of the run's, or the ones named.
  if (spec.points) {
    const std::string points_file =
        spec.points->source ? spec.points->source->file.string() : poses_file;
    std::vector<std::size_t> chosen;
    if (spec.points->names.empty()) {
      for (std::size_t i = 0; i < scene.run.points.size(); ++i) chosen.push_back(i);
      if (chosen.empty())
        throw Error(spec.file.string(), spec.points->line, points_file + " holds no points");
    }
    for (const std::string& name : spec.points->names) {
      const auto it = std::find_if(scene.run.points.begin(), scene.run.points.end(),
                                   [&](const PointTrack& p) { return p.name == name; });
      if (it == scene.run.points.end()) {
        std::vector<std::string_view> names;
        for (const PointTrack& p : scene.run.points) names.push_back(p.name);
        throw Error(spec.file.string(), spec.points->line,
                    "points.names: " + points_file + " has no point '" + name + "'" +
                        (names.empty() ? std::string(" (it holds no points)")
                                       : "; " + OneOfMessage("points.names", name, names)));
      }
      chosen.push_back(static_cast<std::size_t>(it - scene.run.points.begin()));
    }
    // Traces look marker names up in the run's points below; without traces, all of them
    // chosen, the drawn points take the run's (an LS-DYNA binout's nodes are hundreds of MB).
    const bool take = spec.traces.empty() && chosen.size() == scene.run.points.size() &&
                      spec.points->names.empty();
    if (take) {
      model.points = std::move(scene.run.points);
      scene.run.points.clear();
    } else {
      for (std::size_t i : chosen) model.points.push_back(scene.run.points[i]);
    }
    model.points_frame =
        spec.points->frame == RefFrame::kGround ? render::Frame::kGround : render::Frame::kSled;
  }

  // The run is where every drawn segment has data (without segments: the run's own range).
  scene.range = {-1e300, 1e300};
  for (const SegmentSpec& seg : spec.occupant.segments) {
    const TimeRange r = model.poses.Find(seg.name)->Range();
    scene.range.start = std::max(scene.range.start, r.start);
    scene.range.end = std::min(scene.range.end, r.end);
  }
  if (spec.occupant.segments.empty()) {
    std::optional<TimeRange> r;
    for (const PointTrack& p : model.points) {
      const TimeRange pr = p.time->Range();
      r = r ? TimeRange{std::min(r->start, pr.start), std::max(r->end, pr.end)} : pr;
    }
    if (!r) r = scene.run.Range();
    if (!r && model.sled) r = model.sled->Range();
    if (!r)
      throw Error(spec.file.string(), spec.poses.line,
                  poses_file + " has nothing to draw (no segment poses, points or sled track)");
    scene.range = *r;
  }
  if (scene.range.start > scene.range.end)
    throw Error(poses_file, 0, "the segments' time ranges do not overlap");
  for (const SegmentSpec& seg : spec.occupant.segments) {
    const TimeRange r = model.poses.Find(seg.name)->Range();
    if (r.start != scene.range.start || r.end != scene.range.end)
      scene.warnings.push_back(poses_file + ": segment '" + seg.name + "' covers " +
                               Seconds(r.start) + " .. " + Seconds(r.end) +
                               "; the run is cut to the common " + Seconds(scene.range.start) +
                               " .. " + Seconds(scene.range.end));
  }
  if (model.sled) {
    const TimeRange r = model.sled->Range();
    if (r.start > scene.range.start || r.end < scene.range.end)
      scene.warnings.push_back((spec.sled ? spec.sled->string() : poses_file) +
                               ": the sled track covers " + Seconds(r.start) + " .. " +
                               Seconds(r.end) + ", less than the run; its end poses are held");
  }

  // Geometry: one mesh per distinct (file, unit, scale), shared by the bodies that use it.
  std::map<std::tuple<std::string, double, double, double, double>, std::size_t> mesh_of;
  std::vector<std::size_t> polygons;  // per mesh when all its faces have zero area, else 0
  std::map<std::size_t, std::vector<std::string>> zero_area_bodies;
  // `kind` is "segment" or "object", for messages.
  auto load = [&](const char* kind, const std::string& body, const std::filesystem::path& file,
                  double unit, const Eigen::Vector3d& scale) {
    const auto key = std::make_tuple(file.string(), unit, scale.x(), scale.y(), scale.z());
    const std::string label = std::string(kind) + " '" + body + "'";
    if (const auto it = mesh_of.find(key); it != mesh_of.end()) {
      if (polygons[it->second]) zero_area_bodies[it->second].push_back(label);
      return it->second;
    }
    LoadedGeometry g = prefetch.Take(file, unit);
    if (scale != Eigen::Vector3d::Ones()) ScaleMesh(scale, &g.mesh);
    for (auto& w : g.warnings) scene.warnings.push_back(std::move(w));
    polygons.push_back(g.zero_area ? g.polygons : 0);
    if (g.zero_area) zero_area_bodies[polygons.size() - 1].push_back(label);
    GeometryInfo info{body,
                      file,
                      g.format,
                      g.mesh.triangles.size(),
                      g.polygons,
                      g.lines,
                      g.mesh.positions.size(),
                      g.mesh.Bounds()};
    scene.geometry.push_back(info);
    scene.meshes.push_back(std::move(g.mesh));
    mesh_of[key] = scene.meshes.size() - 1;
    return scene.meshes.size() - 1;
  };
  for (const SegmentSpec& seg : spec.occupant.segments) {
    model.bodies.push_back({seg.name,
                            load("segment", seg.name, seg.geometry, seg.metres_per_unit, seg.scale),
                            render::Anchor::kSegment, seg.name, seg.offset, seg.color});
  }
  // A second run compared in the same view: its occupant as a ghost, with this occupant's
  // geometry.
  if (spec.compare) {
    const CompareSpec& c = *spec.compare;
    const crashreel::Run other = ReadRunSource(c.run, spec.file);
    for (const std::string& w : other.warnings) scene.warnings.push_back(w);
    model.compared.push_back(other.poses);
    const std::size_t n = model.bodies.size();
    int ghosts = 0;
    for (std::size_t i = 0; i < n; ++i) {
      render::Body ghost = model.bodies[i];
      if (ghost.anchor != render::Anchor::kSegment || ghost.run != 0) continue;
      if (!other.poses.Find(ghost.segment)) {
        scene.warnings.push_back(c.run.file.string() + ": no poses of segment '" + ghost.segment +
                                 "' to compare (its ghost is not drawn)");
        continue;
      }
      ghost.name += " (compared)";
      ghost.run = model.compared.size();
      ghost.alpha = c.tiles ? 1.0f : static_cast<float>(c.alpha);  // tiles: in a view of its own
      if (c.color) ghost.color = *c.color;
      model.bodies.push_back(ghost);
      ++ghosts;
    }
    if (ghosts == 0)
      throw Error(spec.file.string(), c.line,
                  "compare: " + c.run.file.string() + " has poses of none of the scene's segments");
  }
  if (!model.points.empty()) {
    scene.meshes.push_back(UvSphere(static_cast<float>(spec.points->size / 2)));
    for (std::size_t i = 0; i < model.points.size(); ++i) {
      render::Body body;
      body.name = "point " + model.points[i].name;
      body.mesh = scene.meshes.size() - 1;
      body.anchor = render::Anchor::kPoint;
      body.point = i;
      body.color = spec.points->color;
      model.bodies.push_back(body);
    }
  }
  // Traces: a segment's point or a marker (added to the model's point tracks, undrawn, when
  // `points:` does not draw it).
  for (const TraceSpec& t : spec.traces) {
    render::Trace trace;
    trace.trail = t.trail;
    trace.color = t.color;
    trace.width = static_cast<float>(t.width);
    if (!t.segment.empty()) {
      RequireSegment(model.poses, t.segment, "traces.segment", spec.file, t.line);
      trace.anchor = render::Anchor::kSegment;
      trace.segment = t.segment;
      trace.offset = t.point;
    } else {
      const auto drawn = std::find_if(model.points.begin(), model.points.end(),
                                      [&](const PointTrack& p) { return p.name == t.marker; });
      if (drawn != model.points.end()) {
        trace.point = static_cast<std::size_t>(drawn - model.points.begin());
      } else {
        const auto it = std::find_if(scene.run.points.begin(), scene.run.points.end(),
                                     [&](const PointTrack& p) { return p.name == t.marker; });
        if (it == scene.run.points.end()) {
          std::vector<std::string_view> names;
          for (const PointTrack& p : scene.run.points) names.push_back(p.name);
          throw Error(spec.file.string(), t.line,
                      "traces.marker: the run has no point '" + t.marker + "'" +
                          (names.empty() ? std::string(" (it holds no points)")
                                         : "; " + OneOfMessage("traces.marker", t.marker, names)));
        }
        if (model.points.empty() && spec.points)
          model.points_frame = spec.points->frame == RefFrame::kGround ? render::Frame::kGround
                                                                       : render::Frame::kSled;
        model.points.push_back(*it);
        trace.point = model.points.size() - 1;
      }
      trace.anchor = render::Anchor::kPoint;
    }
    model.traces.push_back(trace);
  }
  // Belts: anchors and body points (tension colours come with the run's channels, in
  // render_setup).
  for (const BeltSpec& b : spec.belts) {
    render::Belt belt;
    belt.name = b.name;
    belt.width = b.width;
    belt.color = b.color;
    for (const BeltSpec::PathPoint& pp : b.path) {
      render::BeltPoint point;
      point.point = pp.point;
      switch (pp.on) {
        case BeltSpec::PathPoint::On::kSled:
          point.anchor = render::Anchor::kSled;
          break;
        case BeltSpec::PathPoint::On::kGround:
          point.anchor = render::Anchor::kGround;
          break;
        case BeltSpec::PathPoint::On::kSegment:
          RequireSegment(model.poses, pp.segment, "belts.path.segment", spec.file, pp.line);
          point.anchor = render::Anchor::kSegment;
          point.segment = pp.segment;
          break;
      }
      belt.path.push_back(point);
    }
    model.belts.push_back(std::move(belt));
  }
  for (const ObjectSpec& object : spec.objects) {
    if (!object.segment.empty())
      RequireSegment(model.poses, object.segment, "objects.segment", spec.file, object.line);
    model.bodies.push_back(
        {object.name,
         load("object", object.name, object.geometry, object.metres_per_unit, object.scale),
         !object.segment.empty()            ? render::Anchor::kSegment
         : object.attach == Attach::kGround ? render::Anchor::kGround
                                            : render::Anchor::kSled,
         object.segment, object.placement, object.color});
  }
  if (deck_parts) AddDeckBodies(*deck_parts, poses_file, &scene);
  // Geometry whose faces all have zero area renders as nothing in a shaded view: say which.
  for (const auto& [mesh, bodies] : zero_area_bodies) {
    std::string names;
    for (const std::string& b : bodies) names += (names.empty() ? "" : ", ") + b;
    scene.warnings.push_back(scene.geometry[mesh].file.string() + ": " + names + ": all " +
                             std::to_string(polygons[mesh]) +
                             " faces have zero area (flat to a line or a point): nothing to "
                             "shade, only edges in wireframe");
  }
  if (spec.view.ref == RefFrame::kGround && !model.sled)
    scene.warnings.push_back(spec.file.string() +
                             ": view.ref is ground but the scene has no sled track; the sled "
                             "frame stands still in the ground frame");
  return scene;
}

}  // namespace crashreel::pipeline
