#include "pipeline/render_setup.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "io/run_file.hpp"
#include "io/text.hpp"
#include "pipeline/plots.hpp"
#include "render/framing.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::pipeline {
namespace {

// Resolves the scene's camera (base settings and keys) into keys of absolute values.
std::vector<render::CameraKey> ResolveKeys(const CameraSpec& c, TimeRange run) {
  const double t0 = run.start;
  std::vector<render::CameraKey> keys;
  render::CameraKey base;
  base.t = t0;
  std::string preset = c.preset;
  double az_offset = c.azimuth_deg, el_offset = c.elevation_deg;
  auto absolute = [&](render::CameraKey* k) {
    double az = 0, el = 0;
    const bool known = render::PresetAngles(preset, &az, &el);
    CRASHREEL_ASSERT(known);
    k->azimuth_deg = az + az_offset;
    k->elevation_deg = std::clamp(el + el_offset, -90.0, 90.0);
  };
  base.zoom = c.zoom;
  base.pan = c.pan;
  absolute(&base);
  if (c.Explicit()) {
    base.explicit_eye = true;
    base.eye = *c.eye;
    base.target = *c.target;
  }
  base.up = c.up.value_or(Eigen::Vector3d(0, 0, -1));
  base.ortho_height = c.ortho_height.value_or(0);
  if (c.keys.empty()) return {base};

  render::CameraKey previous = base;
  for (const CameraKeySpec& spec : c.keys) {
    render::CameraKey k = previous;
    k.t = spec.t_is_fraction ? run.start + spec.t * (run.end - run.start) : spec.t;
    if (&spec != &c.keys.front() && !(k.t > previous.t))
      throw Error(c.file.string(), spec.line,
                  "camera keys must be at increasing times; this one falls at " +
                      std::to_string(k.t) + " s, not after the key before");
    if (spec.preset) {
      // A key that names a preset starts from it: its own dials only.
      preset = *spec.preset;
      az_offset = el_offset = 0;
    }
    if (spec.azimuth_deg) az_offset = *spec.azimuth_deg;
    if (spec.elevation_deg) el_offset = *spec.elevation_deg;
    absolute(&k);
    if (spec.zoom) k.zoom = *spec.zoom;
    if (spec.pan) k.pan = *spec.pan;
    if (spec.eye) {
      k.explicit_eye = true;
      k.eye = *spec.eye;
      k.target = *spec.target;
    }
    keys.push_back(k);
    previous = k;
  }
  return keys;
}

// Round grid spacings per unit, in that unit.
std::vector<double> Candidates(const std::string& unit) {
  if (unit == "in") return {1, 2, 3, 6, 12, 24, 36, 60, 120, 240};
  if (unit == "ft") return {0.25, 0.5, 1, 2, 5, 10, 20, 50};
  if (unit == "mm") return {5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000};
  if (unit == "cm") return {0.5, 1, 2, 2.5, 5, 10, 20, 25, 50, 100, 200, 500};
  return {0.005, 0.01, 0.02, 0.025, 0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 5, 10, 20, 50};
}

void AddLine(Mesh* m, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const auto i = static_cast<std::uint32_t>(m->positions.size());
  m->positions.push_back(a.cast<float>());
  m->positions.push_back(b.cast<float>());
  m->edges.push_back({i, i + 1});
}

// Grid lines on multiples of `spacing` covering [lo, hi] with a margin of one spacing.
std::vector<double> Ticks(double lo, double hi, double spacing) {
  std::vector<double> ticks;
  const double first = std::floor(lo / spacing) - 1, last = std::ceil(hi / spacing) + 1;
  for (double k = first; k <= last && ticks.size() < 400; ++k) ticks.push_back(k * spacing);
  return ticks;
}

// The run whose channels the panel plots or belts are coloured by: `source` (panel.source),
// else the run of `poses:`, else (a pose file without channels) the channels.csv of the run
// folder it lies in.
crashreel::Run ChannelRun(const LoadedScene& scene, const std::optional<RunSourceSpec>& source,
                          int line) {
  const SceneSpec& spec = scene.spec;
  auto read = [&](const RunSourceSpec& src) { return ReadRunSource(src, spec.file); };
  if (source) return read(*source);
  if (!scene.run.channels.empty()) return scene.run;
  const std::filesystem::path beside = spec.poses.file.parent_path() / "channels.csv";
  std::error_code ec;
  if (!std::filesystem::is_directory(spec.poses.file, ec) && std::filesystem::exists(beside, ec)) {
    RunSourceSpec src;
    src.file = beside;
    src.line = line;
    crashreel::Run run = read(src);
    // A run folder's events (simulate's head strike) mark the panel's plots as they mark
    // `crashreel plot`'s of the folder.
    const std::filesystem::path events = spec.poses.file.parent_path() / "events.csv";
    if (run.events.empty() && std::filesystem::exists(events, ec))
      run.events = ParseEventsCsv(ReadTextFile(events.string()), events.string());
    return run;
  }
  return scene.run;
}

}  // namespace

double GridSpacing(const std::string& unit, double metres_per_unit, double extent) {
  const std::vector<double> candidates = Candidates(unit);
  for (double c : candidates)
    if (extent / (c * metres_per_unit) <= 24) return c * metres_per_unit;
  return candidates.back() * metres_per_unit;
}

Mesh FloorGrid(const Eigen::AlignedBox3d& box, double z, double spacing) {
  Mesh m;
  const std::vector<double> xs = Ticks(box.min().x(), box.max().x(), spacing);
  const std::vector<double> ys = Ticks(box.min().y(), box.max().y(), spacing);
  for (double x : xs) AddLine(&m, {x, ys.front(), z}, {x, ys.back(), z});
  for (double y : ys) AddLine(&m, {xs.front(), y, z}, {xs.back(), y, z});
  return m;
}

Mesh BackdropGrid(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& across, double spacing) {
  Mesh m;
  double lo = 1e300, hi = -1e300;
  for (const auto& corner : render::Corners(box)) {
    lo = std::min(lo, across.dot(corner));
    hi = std::max(hi, across.dot(corner));
  }
  const std::vector<double> us = Ticks(lo, hi, spacing);
  // From the floor (the box's lowest point, largest z) up; no lines below the floor.
  std::vector<double> zs = Ticks(box.min().z(), box.max().z(), spacing);
  zs.erase(std::remove_if(zs.begin(), zs.end(), [&](double z) { return z > box.max().z() + 1e-9; }),
           zs.end());
  zs.push_back(box.max().z());
  const Eigen::Vector3d base = origin - across.dot(origin) * across;  // the plane's offset
  auto at = [&](double u, double z) {
    Eigen::Vector3d p = base + u * across;
    p.z() = z;
    return p;
  };
  for (double u : us) AddLine(&m, at(u, zs.front()), at(u, box.max().z()));
  for (double z : zs) AddLine(&m, at(us.front(), z), at(us.back(), z));
  return m;
}

namespace {
render::Camera Followed(render::Camera c, const render::FollowPath& follow, double t) {
  if (!follow.empty()) {
    const Eigen::Vector3d d = follow.At(t);
    c.eye += d;
    c.target += d;
  }
  return c;
}
}  // namespace

render::DrawList RenderSetup::At(double t) const {
  return render::BuildDrawList(model, t, frame, Followed(camera.front().At(t), follow, t), style);
}

render::DrawList RenderSetup::AtTile(std::size_t i, double t) const {
  const Tile& tile = tiles.at(i);
  return render::BuildDrawList(tile.model ? *tile.model : model, t, frame,
                               Followed(tile.camera.front().At(t), follow, t), tile.style);
}

FrameRenderer::FrameRenderer(const RenderSetup& setup)
    : setup_(setup),
      renderer_(std::make_unique<render::Renderer>(render::RendererOptions{
          static_cast<int>(setup.tiles.empty() ? setup.view_area.width
                                               : setup.tiles.front().area.width),
          static_cast<int>(setup.tiles.empty() ? setup.view_area.height
                                               : setup.tiles.front().area.height),
          setup.output.antialias})) {
  for (const Mesh& mesh : setup.meshes) renderer_->AddMesh(mesh);
  if (!setup.panel.empty()) {
    plots_ = setup.panel;
    plot_areas_ = render::StackAreas(setup.panel_area, static_cast<int>(plots_.size()),
                                     std::round(0.02 * setup.output.height));
    render::AlignStacked(&plots_, plot_areas_, PanelStyle());
  }
  const OverlaySpec& o = setup.overlay;
  if (o.time || o.frame || !o.title.empty() || !setup.legend.empty() || setup.force_key)
    text_ = std::make_unique<render::TextOverlay>(setup.output.height, setup.style.background);
  if (!setup.tiles.empty())
    tile_text_ = std::make_unique<render::TextOverlay>(
        static_cast<int>(std::max(setup.tiles.front().area.height, 0.6 * setup.output.height)),
        setup.style.background);
}

FrameRenderer::~FrameRenderer() = default;

double ForceKeyForce(const ForceScaleSpec& key, double pixels_per_metre, double view_height) {
  // The smallest 1, 2, 5 x 10^k multiple of the scale's force at least 1/16 of the view high.
  const double min_length = view_height / 16;
  double multiple = 1;
  for (int decade = -6; decade <= 9; ++decade)
    for (double m : {1.0, 2.0, 5.0}) {
      const double candidate = m * std::pow(10.0, decade);
      const double length =
          candidate * key.force * key.force_to_si * key.metres_per_newton * pixels_per_metre;
      if (length >= min_length) return candidate * key.force;
      multiple = candidate;
    }
  return multiple * key.force;
}

double PixelsPerMetre(const render::Camera& camera, double view_height) {
  if (camera.projection == render::Projection::kOrthographic)
    return view_height / camera.ortho_height;
  // At the target's depth.
  const double distance = (camera.target - camera.eye).norm();
  return view_height / (2 * distance * std::tan(0.5 * camera.fov_deg * kDegToRad));
}

render::PlotStyle FrameRenderer::PanelStyle() const {
  const double h = setup_.output.height;
  render::PlotStyle style;
  style.font = std::max(9.0, 12.0 * h / 720.0);
  style.line_width = 1.5 * std::max(1.0, h / 720.0);
  style.background = setup_.style.background;
  return style;
}

void FrameRenderer::DrawForceKey(double t, Image* out) {
  const ForceScaleSpec& key = *setup_.force_key;
  // The first view's camera (a tile's when the frame is tiled): the key is to its scale.
  const bool tiled = !setup_.tiles.empty();
  const render::PlotArea& area = tiled ? setup_.tiles.front().area : setup_.view_area;
  const render::Camera camera = tiled ? setup_.AtTile(0, t).camera : setup_.At(t).camera;
  const double ppm = PixelsPerMetre(camera, area.height);
  const double force = ForceKeyForce(key, ppm, area.height);
  const double length = force * key.force_to_si * key.metres_per_newton * ppm;
  char label[64];
  std::snprintf(label, sizeof label, "%g %s", force, key.force_unit.c_str());
  render::PlotStyle style;
  style.font = std::max(9.0, 13.0 * setup_.output.height / 720.0);
  style.line_width = 1.5 * std::max(1.0, setup_.output.height / 720.0);
  style.background = setup_.style.background;
  const double margin = std::round(0.02 * setup_.output.height);
  // Bottom right of the view, or of the first tile above its label (the key is that tile's).
  const double above_label =
      tile_text_ ? 1.5 * tile_text_->PixelSize() + 1.5 * tile_text_->Margin() : 0.0;
  const double bottom = area.y + area.height - margin - above_label;
  render::DrawArrowKey(length, label, render::ForceArrow().color, area.x + area.width - margin,
                       bottom, out, style);
}

void FrameRenderer::Draw(double t, std::int64_t frame, Image* out) {
  // Deformable parts take this instant's vertices (re-uploaded: their normals change too).
  for (const render::Deformable& d : setup_.model.deformables) {
    render::DeformMesh(setup_.model, d, setup_.meshes.at(d.mesh), t, &deformed_);
    renderer_->UpdateMesh(d.mesh, deformed_);
  }
  const int w = setup_.output.width, h = setup_.output.height;
  const Eigen::Vector3f& bg = setup_.style.background;
  const std::uint8_t fill[4] = {static_cast<std::uint8_t>(std::lround(bg.x() * 255)),
                                static_cast<std::uint8_t>(std::lround(bg.y() * 255)),
                                static_cast<std::uint8_t>(std::lround(bg.z() * 255)), 255};
  auto fill_area = [&](const render::PlotArea& a) {
    for (int y = static_cast<int>(a.y); y < static_cast<int>(a.y + a.height); ++y)
      for (int x = static_cast<int>(a.x); x < static_cast<int>(a.x + a.width); ++x)
        std::memcpy(out->Pixel(x, y), fill, 4);
  };
  auto copy_in = [&](const render::PlotArea& a) {
    const int vx = static_cast<int>(a.x), vy = static_cast<int>(a.y);
    const std::size_t row = static_cast<std::size_t>(view_.width) * 4;
    for (int y = 0; y < view_.height; ++y)
      std::memcpy(out->Pixel(vx, vy + y), view_.Pixel(0, y), row);
  };
  if (!setup_.tiles.empty()) {
    // Each tile drawn apart, labelled in its corner and copied into its place; what the tiles
    // leave of the view area (a pixel or two) in the background colour.
    if (out->width != w || out->height != h) *out = Image(w, h);
    const render::PlotArea& va = setup_.view_area;
    const render::PlotArea& last = setup_.tiles.back().area;  // the bottom-right tile
    const double right = last.x + last.width, bottom = last.y + last.height;
    fill_area({right, va.y, va.x + va.width - right, va.height});
    fill_area({va.x, bottom, right - va.x, va.y + va.height - bottom});
    for (std::size_t i = 0; i < setup_.tiles.size(); ++i) {
      renderer_->Draw(setup_.AtTile(i, t), &view_);
      if (!setup_.tiles[i].label.empty())
        tile_text_->Draw({{setup_.tiles[i].label, render::TextAnchor::kBottomRight}}, &view_);
      copy_in(setup_.tiles[i].area);
    }
    // Hairlines between the tiles, a little darker (or lighter) than the background.
    const float luminance = 0.2126f * bg.x() + 0.7152f * bg.y() + 0.0722f * bg.z();
    const float ink = luminance > 0.5f ? 0.0f : 1.0f;
    std::uint8_t line[4];
    for (int c = 0; c < 3; ++c)
      line[c] = static_cast<std::uint8_t>(std::lround((0.75f * bg[c] + 0.25f * ink) * 255));
    line[3] = 255;
    for (const auto& tile : setup_.tiles) {
      const int x0 = static_cast<int>(tile.area.x), y0 = static_cast<int>(tile.area.y);
      const int x1 = static_cast<int>(tile.area.x + tile.area.width),
                y1 = static_cast<int>(tile.area.y + tile.area.height);
      if (x0 > static_cast<int>(setup_.view_area.x))
        for (int y = y0; y < y1; ++y) std::memcpy(out->Pixel(x0, y), line, 4);
      if (y0 > static_cast<int>(setup_.view_area.y))
        for (int x = x0; x < x1; ++x) std::memcpy(out->Pixel(x, y0), line, 4);
    }
  } else if (plots_.empty()) {
    renderer_->Draw(setup_.At(t), out);
  }
  if (!plots_.empty()) {
    // The 3-D view drawn apart and copied in, then the plots with the cursor at t.
    if (out->width != w || out->height != h) *out = Image(w, h);
    if (setup_.tiles.empty()) {
      renderer_->Draw(setup_.At(t), &view_);
      copy_in(setup_.view_area);
    }
    // The panel's background (the gaps between the plots), then the plots.
    fill_area(setup_.panel_area);
    const render::PlotStyle style = PanelStyle();
    for (std::size_t i = 0; i < plots_.size(); ++i) {
      plots_[i].cursor = t;
      render::DrawPlot(plots_[i], plot_areas_[i], out, style);
    }
  }
  if (setup_.force_key) DrawForceKey(t, out);
  // The deepest dent's depth, under the time stamp: what the magenta line shows.
  dents_.clear();
  if (setup_.force_key) {
    const render::Arrow* deepest = nullptr;
    const render::DrawList list = setup_.tiles.empty() ? setup_.At(t) : setup_.AtTile(0, t);
    for (const render::Arrow& a : list.arrows)
      if (a.deflection > 0 && (!deepest || a.deflection > deepest->deflection)) deepest = &a;
    if (deepest) {
      char line[160];
      std::snprintf(line, sizeof line, "%s dent %.2f %s", deepest->name.c_str(),
                    deepest->deflection / setup_.metres_per_unit, setup_.length_unit.c_str());
      dents_.push_back(line);
    }
  }
  if (!text_) return;
  const OverlaySpec& o = setup_.overlay;
  std::vector<render::TextItem> items;
  if (o.time)
    items.push_back({render::FormatTime(o.time_format, t, o.time_unit == "ms" ? 1000.0 : 1.0),
                     render::TextAnchor::kTopLeft});
  if (!o.title.empty()) items.push_back({o.title, render::TextAnchor::kTopCenter});
  if (o.frame) items.push_back({"frame " + std::to_string(frame), render::TextAnchor::kTopRight});
  if (!setup_.legend.empty()) items.push_back({setup_.legend, render::TextAnchor::kBottomLeft});
  for (const std::string& line : dents_) items.push_back({line, render::TextAnchor::kTopLeft});
  text_->Draw(items, out);
}

namespace {
RenderSetup Prepare(const LoadedScene& scene, std::vector<PointTrack>* taken_points);
}  // namespace

RenderSetup PrepareRender(const LoadedScene& scene) { return Prepare(scene, nullptr); }

RenderSetup PrepareRender(LoadedScene&& scene) {
  std::vector<PointTrack> points = std::move(scene.model.points);
  scene.model.points.clear();
  return Prepare(scene, &points);
}

namespace {

RenderSetup Prepare(const LoadedScene& scene, std::vector<PointTrack>* taken_points) {
  const SceneSpec& spec = scene.spec;
  RenderSetup setup;
  setup.overlay = spec.overlay;
  setup.output = spec.output;
  if (const auto problem = render::CheckTimeFormat(spec.overlay.time_format))
    throw Error(spec.file.string(), spec.overlay.time_format_line,
                "overlay.time_format: " + *problem);
  setup.model = scene.model;
  if (taken_points) setup.model.points = std::move(*taken_points);
  std::array<std::string, 2> compare_labels;
  setup.meshes = scene.meshes;
  if (const auto& c = spec.compare) {
    // A run is named by its folder (poses.csv of a run folder) or its file's stem.
    auto name = [](const std::filesystem::path& p) {
      const std::filesystem::path a = std::filesystem::absolute(p).lexically_normal();
      if (std::filesystem::is_directory(a))
        return (a.filename().empty() ? a.parent_path().filename() : a.filename()).string();
      return (a.stem() == "poses" ? a.parent_path().filename() : a.stem()).string();
    };
    compare_labels = {c->label_main.empty() ? name(spec.poses.file) : c->label_main,
                      c->label.empty() ? name(c->run.file) : c->label};
    if (!c->tiles) setup.legend = "solid: " + compare_labels[0] + "   ghost: " + compare_labels[1];
  }
  setup.frame = scene.frame();
  setup.style = scene.style();

  // The second seat row: the row's objects again, one row pitch ahead.
  if (spec.seat2) {
    std::vector<std::string> row;
    for (const ObjectSpec& o : spec.objects)
      if (o.row) row.push_back(o.name);
    if (row.empty())  // nothing marked: the objects named seat...
      for (const ObjectSpec& o : spec.objects)
        if (o.name.rfind("seat", 0) == 0) row.push_back(o.name);
    if (row.empty())
      throw Error(spec.file.string(), 0,
                  "seat2: no object forms the seat row (mark the seat's objects with row: true)");
    std::vector<std::string> riding;  // row objects on a segment (a stroking seat's pan)
    for (const ObjectSpec& o : spec.objects)
      if (!o.segment.empty()) riding.push_back(o.name);
    const std::size_t n = setup.model.bodies.size();
    for (std::size_t i = 0; i < n; ++i) {
      render::Body body = setup.model.bodies[i];
      if (std::find(row.begin(), row.end(), body.name) == row.end()) continue;
      if (body.anchor == render::Anchor::kSegment) {
        // The occupant's segments stay; a row object riding a structure body of this run is
        // copied where it stands at rest (the row ahead has no occupant moving it).
        if (std::find(riding.begin(), riding.end(), body.name) == riding.end()) continue;
        body.anchor = render::Anchor::kSled;
        body.segment.clear();
      }
      body.name += " (row 2)";
      body.offset =
          Pose{Eigen::Vector3d(spec.seat2->row_pitch, 0, 0), Eigen::Quaterniond::Identity()} *
          body.offset;
      setup.model.bodies.push_back(body);
    }
  }

  // Belts coloured by tension: the channel from the run (or its folder's channels.csv).
  // The run's channels, read once for the belts and the panel (a pose file's run folder holds
  // them in channels.csv beside it).
  std::optional<crashreel::Run> run_channels;
  auto channels_of_run = [&](int line) -> const crashreel::Run& {
    if (!run_channels) run_channels = ChannelRun(scene, std::nullopt, line);
    return *run_channels;
  };
  for (std::size_t i = 0; i < spec.belts.size(); ++i) {
    const BeltSpec& b = spec.belts[i];
    if (b.tension.empty()) continue;
    const crashreel::Run& belt_channels = channels_of_run(b.line);
    const Channel* c = belt_channels.FindChannel(b.tension);
    if (!c) {
      std::vector<std::string_view> names;
      for (const Channel& ch : belt_channels.channels) names.push_back(ch.name);
      throw Error(spec.file.string(), b.line,
                  "belts.tension: the run has no channel '" + b.tension + "'" +
                      (names.empty() ? std::string(" (it holds no channels)")
                                     : "; " + OneOfMessage("belts.tension", b.tension, names)));
    }
    if (c->quantity != Quantity::kForce)
      throw Error(spec.file.string(), b.line,
                  "belts.tension: channel '" + b.tension + "' is not a force (" +
                      (c->unit_of_origin.empty() ? std::string("no unit") : c->unit_of_origin) +
                      ")");
    render::Belt& belt = setup.model.belts.at(i);
    belt.tension_time = c->time;
    belt.tension = c->values;
    double peak = 0;
    for (double v : c->values)
      if (std::isfinite(v)) peak = std::max(peak, v);
    belt.tension_full = b.tension_full.value_or(peak);
  }

  // Force arrows: a contact's recorded point and normal force, a belt's tension at its
  // anchors, or channels at a given point.
  setup.length_unit = spec.units;
  setup.metres_per_unit = spec.metres_per_unit;
  if (spec.force_scale && !spec.forces.empty()) {
    setup.model.force_scale = spec.force_scale->metres_per_newton;
    setup.force_key = *spec.force_scale;
  }
  for (const ForceSpec& f : spec.forces) {
    auto fail = [&](const std::string& message) -> Error {
      return Error(spec.file.string(), f.line, message);
    };
    if (f.kind == ForceSpec::Kind::kBelt) {
      std::size_t i = 0;
      while (i < spec.belts.size() && spec.belts[i].name != f.belt) ++i;
      if (i == spec.belts.size()) {
        std::vector<std::string_view> names;
        for (const BeltSpec& b : spec.belts) names.push_back(b.name);
        throw fail("forces.belt: the scene has no belt '" + f.belt + "'" +
                   (names.empty() ? std::string(" (it has no belts:)")
                                  : "; " + OneOfMessage("forces.belt", f.belt, names)));
      }
      if (spec.belts[i].tension.empty())
        throw fail("forces.belt: belt '" + f.belt + "' has no tension: channel to draw");
      setup.model.belts.at(i).arrows = true;
      continue;
    }
    const crashreel::Run& run = channels_of_run(f.line);
    auto channel = [&](const std::string& name, Quantity quantity, const std::string& key,
                       const std::string& what) -> const Channel& {
      const Channel* c = run.FindChannel(name);
      if (!c) {
        std::vector<std::string_view> names;
        for (const Channel& ch : run.channels) names.push_back(ch.name);
        throw fail(key + ": the run has no channel '" + name + "'" + what +
                   (names.empty() ? std::string(" (it holds no channels)")
                                  : "; " + OneOfMessage(key, name, names)));
      }
      if (c->quantity != quantity)
        throw fail(key + ": channel '" + name + "' is not a " +
                   std::string(QuantityName(quantity)) + " (" +
                   (c->unit_of_origin.empty() ? std::string("no unit") : c->unit_of_origin) + ")");
      return *c;
    };
    auto same_time = [&](const Channel& a, const Channel& b, const std::string& key) {
      if (a.time != b.time && (!a.time || !b.time || a.time->times != b.time->times))
        throw fail(key + ": channels '" + a.name + "' and '" + b.name +
                   "' have different time bases");
    };
    render::ForceArrow arrow;
    arrow.push = !f.pull;
    if (f.color) arrow.color = *f.color;
    // The direction of components, per sample (zero where they vanish).
    auto directions = [](const std::vector<const Channel*>& c) {
      std::vector<Eigen::Vector3d> d;
      std::vector<double> magnitude;
      for (std::size_t k = 0; k < c[0]->values.size(); ++k) {
        Eigen::Vector3d v(c[0]->values[k], c.size() == 3 ? c[1]->values[k] : 0.0,
                          c.back()->values[k]);
        if (!v.allFinite()) v.setZero();
        magnitude.push_back(v.norm());
        d.push_back(v.norm() > 0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero());
      }
      return std::pair{d, magnitude};
    };
    if (f.kind == ForceSpec::Kind::kContact) {
      const std::string key = "forces.contact";
      const std::string recorded =
          " (crashreel simulate records a contact's point of action for contacts that touched)";
      const Channel& force = channel(f.contact + "_force", Quantity::kForce, key, "");
      const Channel& px = channel(f.contact + "_px", Quantity::kLength, key, recorded);
      const Channel& pz = channel(f.contact + "_pz", Quantity::kLength, key, recorded);
      const Channel& fx = channel(f.contact + "_fx", Quantity::kForce, key, recorded);
      const Channel& fz = channel(f.contact + "_fz", Quantity::kForce, key, recorded);
      for (const Channel* c : {&px, &pz, &fx, &fz}) same_time(force, *c, key);
      arrow.name = f.contact;
      arrow.time = force.time;
      arrow.force = force.values;
      arrow.at.anchor = render::Anchor::kSled;
      for (std::size_t k = 0; k < px.values.size(); ++k)
        arrow.points.emplace_back(px.values[k], f.y, pz.values[k]);
      arrow.directions = directions({&fx, &fz}).first;
      // The dent: its depth and width, when the run records them.
      const Channel* depth = run.FindChannel(f.contact + "_deflection");
      const Channel* lo = run.FindChannel(f.contact + "_dent_lo");
      const Channel* hi = run.FindChannel(f.contact + "_dent_hi");
      if (depth && lo && hi && depth->quantity == Quantity::kLength &&
          lo->quantity == Quantity::kLength && hi->quantity == Quantity::kLength) {
        same_time(force, *depth, key);
        same_time(force, *lo, key);
        same_time(force, *hi, key);
        arrow.deflection = depth->values;
        arrow.dent_lo = lo->values;
        arrow.dent_hi = hi->values;
      }
    } else {
      const std::string key = f.force.empty() ? "forces.components" : "forces.force";
      switch (f.at.on) {
        case BeltSpec::PathPoint::On::kSled:
          arrow.at.anchor = render::Anchor::kSled;
          break;
        case BeltSpec::PathPoint::On::kGround:
          arrow.at.anchor = render::Anchor::kGround;
          break;
        case BeltSpec::PathPoint::On::kSegment:
          RequireSegment(setup.model.poses, f.at.segment, "forces.segment", spec.file, f.line);
          arrow.at.anchor = render::Anchor::kSegment;
          arrow.at.segment = f.at.segment;
          break;
      }
      arrow.at.point = f.at.point;
      if (!f.force.empty()) {
        const Channel& force = channel(f.force, Quantity::kForce, key, "");
        arrow.name = f.force;
        arrow.time = force.time;
        arrow.force = force.values;
        arrow.direction = f.direction;
      } else {
        std::vector<const Channel*> c;
        for (const std::string& name : f.components)
          c.push_back(&channel(name, Quantity::kForce, key, ""));
        for (const Channel* other : c) same_time(*c[0], *other, key);
        arrow.name = f.components[0];
        arrow.time = c[0]->time;
        std::tie(arrow.directions, arrow.force) = directions(c);
      }
    }
    setup.model.forces.push_back(std::move(arrow));
  }

  // The plot panel beside (or below) the view: the view's aspect frames the camera.
  setup.view_area = {0, 0, static_cast<double>(spec.output.width),
                     static_cast<double>(spec.output.height)};
  if (spec.panel) {
    const PanelSpec& p = *spec.panel;
    const double w = spec.output.width, h = spec.output.height;
    if (p.right) {
      const double pw = std::round(w * p.size);
      setup.view_area = {0, 0, w - pw, h};
      setup.panel_area = {w - pw, 0, pw, h};
    } else {
      const double ph = std::round(h * p.size);
      setup.view_area = {0, 0, w, h - ph};
      setup.panel_area = {0, h - ph, w, ph};
    }
    if (setup.view_area.width < 16 || setup.view_area.height < 16 || setup.panel_area.width < 64 ||
        setup.panel_area.height < 48 * static_cast<double>(p.plots.size()))
      throw Error(spec.file.string(), p.line,
                  "panel: a " + std::to_string(spec.output.width) + "x" +
                      std::to_string(spec.output.height) + " frame is too small for the view and " +
                      std::to_string(p.plots.size()) + " plots");
    const crashreel::Run channels =
        p.source ? ChannelRun(scene, p.source, p.line) : channels_of_run(p.line);
    for (const PanelPlotSpec& ps : p.plots) {
      ChannelPlotSpec c;
      c.channels = ps.channels;
      c.title = ps.title;
      c.cfc = ps.cfc;
      if (ps.hic_window) c.hic_window = *ps.hic_window;
      c.line = ps.line;
      try {
        setup.panel.push_back(BuildChannelPlot(c, {{&channels, channels.title}}));
      } catch (const Error& e) {
        throw Error(spec.file.string(), ps.line, "panel: " + std::string(e.what()));
      }
      // The panel's time axis is the run's: the cursor travels the whole movie.
      setup.panel.back().t_min = scene.range.start;
      setup.panel.back().t_max = scene.range.end;
    }
  }
  const double aspect = setup.view_area.width / setup.view_area.height;
  const std::vector<Eigen::Vector3d> animation =
      render::FramingPoints(setup.model, setup.meshes, scene.range, setup.frame);
  for (const auto& p : animation) setup.bounds.extend(p);
  // A follow camera frames the start (unless told otherwise) and moves with its point.
  const CameraFit fit =
      spec.camera.follow && !spec.camera.fit_given ? CameraFit::kInitial : spec.camera.fit;
  std::optional<Eigen::Vector3d> follow_start;  // the followed point at the run's start
  if (const auto& f = spec.camera.follow) {
    RequireSegment(setup.model.poses, f->segment, "camera.follow",
                   spec.camera.file.empty() ? spec.file : spec.camera.file, f->line);
    // The point's path in the frame the camera rides, at the track's samples within the run.
    render::Body point;
    point.anchor = render::Anchor::kSegment;
    point.segment = f->segment;
    point.offset.p = f->point;
    std::vector<double> times;
    std::vector<Eigen::Vector3d> path;
    for (double t : setup.model.poses.Find(f->segment)->times)
      if (t >= scene.range.start && t <= scene.range.end) times.push_back(t);
    if (times.empty() || times.front() > scene.range.start)
      times.insert(times.begin(), scene.range.start);
    for (double t : times) path.push_back(setup.model.BodyPose(point, t, setup.frame).p);
    follow_start = path.front();
    setup.follow = render::FollowPath(times, path, f->smoothing);
  }
  std::vector<Eigen::Vector3d> framing;
  switch (fit) {
    case CameraFit::kAnimation:
      framing = animation;
      break;
    case CameraFit::kInitial:
      framing = render::FramingPoints(setup.model, setup.meshes,
                                      {scene.range.start, scene.range.start}, setup.frame, 1);
      break;
    case CameraFit::kBounds:
      framing = render::Corners(spec.camera.bounds);
      break;
  }
  // A follow camera centres its point: the framing points with their reflections through it
  // (at the start) fit a view centred there that still holds what they held.
  if (follow_start) {
    const Eigen::Vector3d centre = *follow_start;
    const std::size_t n = framing.size();
    for (std::size_t i = 0; i < n; ++i) framing.push_back(2 * centre - framing[i]);
    framing.push_back(centre);
  }
  const std::vector<render::CameraKey> keys = ResolveKeys(spec.camera, scene.range);
  setup.camera.emplace_back(keys, render::Lens{spec.camera.perspective, spec.camera.fov_deg},
                            framing, aspect);
  // Multi-view: the view area split into equal tiles, each the scene's camera with its view's
  // changes, fitted to the same framing at its own aspect.
  if (const auto& tiles = spec.tiles) {
    const int tw = static_cast<int>(setup.view_area.width) / tiles->columns;
    const int th = static_cast<int>(setup.view_area.height) / tiles->rows;
    if (tw < 16 || th < 16)
      throw Error(spec.file.string(), tiles->line,
                  "tiles: a " + std::to_string(static_cast<int>(setup.view_area.width)) + "x" +
                      std::to_string(static_cast<int>(setup.view_area.height)) +
                      " view is too small for " + std::to_string(tiles->columns) + "x" +
                      std::to_string(tiles->rows) + " tiles");
    for (std::size_t i = 0; i < tiles->views.size(); ++i) {
      const TileSpec& v = tiles->views[i];
      CameraSpec c = spec.camera;
      if (v.preset) {
        c.preset = *v.preset;
        c.azimuth_deg = c.elevation_deg = 0;  // a preset's own view, as on the command line
      }
      if (v.zoom) c.zoom = *v.zoom;
      if (v.azimuth_deg) c.azimuth_deg = *v.azimuth_deg;
      if (v.elevation_deg) c.elevation_deg = *v.elevation_deg;
      if (v.perspective) c.perspective = *v.perspective;
      RenderSetup::Tile tile;
      const int col = static_cast<int>(i) % tiles->columns,
                row = static_cast<int>(i) / tiles->columns;
      tile.area = {setup.view_area.x + col * tw, setup.view_area.y + row * th,
                   static_cast<double>(tw), static_cast<double>(th)};
      tile.camera.emplace_back(ResolveKeys(c, scene.range), render::Lens{c.perspective, c.fov_deg},
                               framing, static_cast<double>(tw) / th);
      tile.style = setup.style;
      if (v.mode)
        tile.style.mode = *v.mode == ViewMode::kShaded      ? render::Mode::kShaded
                          : *v.mode == ViewMode::kWireframe ? render::Mode::kWireframe
                                                            : render::Mode::kHiddenLine;
      tile.label = v.label.value_or(c.preset);
      setup.tiles.push_back(std::move(tile));
    }
  }

  if (spec.view.grid && !setup.bounds.isEmpty()) {
    const Eigen::AlignedBox3d& b = setup.bounds;
    const double extent = std::max(b.sizes().x(), b.sizes().y());
    setup.grid_spacing = spec.view.grid_spacing.value_or(
        GridSpacing(spec.units, spec.metres_per_unit, std::max(extent, 1e-3)));
    // Unobtrusive: a little darker (or lighter) than the background.
    const Eigen::Vector3f bg = setup.style.background;
    const float luminance = 0.2126f * bg.x() + 0.7152f * bg.y() + 0.0722f * bg.z();
    const Eigen::Vector3f ink =
        luminance > 0.5f ? Eigen::Vector3f::Zero() : Eigen::Vector3f::Ones();
    const Eigen::Vector3f color = 0.8f * bg + 0.2f * ink;
    const render::Anchor anchor =
        setup.frame == render::Frame::kGround ? render::Anchor::kGround : render::Anchor::kSled;
    auto add = [&](Mesh mesh, const std::string& name) {
      if (mesh.edges.empty()) return;
      setup.meshes.push_back(std::move(mesh));
      render::Body body{name, setup.meshes.size() - 1, anchor, "", {}, color, true};
      setup.model.bodies.insert(setup.model.bodies.begin(), body);
    };
    // On the floor: z = 0 of the frame when something reaches down to it (the assets' floor
    // top), else the lowest point the animation covers (z is down); a hair above, so a floor
    // surface there does not hide it.
    const double floor_z = spec.view.grid_z.value_or(std::min(b.max().z(), 0.0)) - 5e-4;
    add(FloorGrid(b, floor_z, setup.grid_spacing), "grid");
    // Looking about horizontally, a floor grid is seen edge-on: a vertical grid behind the
    // scene shows the excursions instead. Only for a camera that does not move.
    const render::CameraKey& k = keys.front();
    if (keys.size() == 1 && !k.explicit_eye && std::abs(k.elevation_deg) < 30 &&
        setup.follow.empty() && setup.tiles.empty()) {
      const Eigen::Vector3d to_eye = render::EyeDirection(k.azimuth_deg, 0);
      const Eigen::Vector3d across = Eigen::Vector3d(-to_eye.y(), to_eye.x(), 0).normalized();
      double far = 1e300;
      for (const auto& corner : render::Corners(b)) far = std::min(far, to_eye.dot(corner));
      add(BackdropGrid(b, far * to_eye, across, setup.grid_spacing), "backdrop grid");
    }
  }
  // Compare in tiles: this run on the left, the other on the right, the scene's camera fitted
  // to both runs' framing in each (identical framing), labelled, sharing the time stamp. The
  // traces, belts and forces are this run's: drawn in its tile only.
  if (spec.compare && spec.compare->tiles) {
    const int tw = static_cast<int>(setup.view_area.width) / 2;
    const int th = static_cast<int>(setup.view_area.height);
    if (tw < 16 || th < 16)
      throw Error(spec.file.string(), spec.compare->line,
                  "compare: a " + std::to_string(static_cast<int>(setup.view_area.width)) + "x" +
                      std::to_string(th) + " view is too small for two tiles");
    auto own = std::make_shared<render::Model>(setup.model);
    auto other = std::make_shared<render::Model>(setup.model);
    auto of_run = [](render::Model* m, bool compared) {
      std::vector<render::Body> kept;
      for (const render::Body& b : m->bodies) {
        const bool occupant = b.anchor == render::Anchor::kSegment;
        if (!occupant || (b.run > 0) == compared) kept.push_back(b);
      }
      m->bodies = std::move(kept);
    };
    of_run(own.get(), false);
    of_run(other.get(), true);
    other->traces.clear();
    other->belts.clear();
    other->forces.clear();
    for (int i = 0; i < 2; ++i) {
      RenderSetup::Tile tile;
      tile.area = {setup.view_area.x + i * tw, setup.view_area.y, static_cast<double>(tw),
                   static_cast<double>(th)};
      tile.camera.emplace_back(keys, render::Lens{spec.camera.perspective, spec.camera.fov_deg},
                               framing, static_cast<double>(tw) / th);
      tile.style = setup.style;
      tile.label = compare_labels[static_cast<std::size_t>(i)];
      tile.model = i == 0 ? own : other;
      setup.tiles.push_back(std::move(tile));
    }
  }
  return setup;
}

}  // namespace

}  // namespace crashreel::pipeline
