#include "io/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <map>

#include "io/internal/yaml_reader.hpp"
#include "io/lsdyna_deck.hpp"
#include "io/opensim_scene.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {
namespace {

using Reader = YamlReader;

// An LS-DYNA deck's units: `mm-ms-kg` or `{ length: mm, time: ms, mass: kg }`.
LsDynaUnits ParseDeckUnits(const Reader& r, const YAML::Node& v, const std::string& where) {
  try {
    if (v.IsScalar()) return ParseLsDynaUnits(v.Scalar());
    if (!v.IsMap())
      r.Fail(v, where + " must be LENGTH-TIME-MASS (mm-ms-kg) or { length, time, mass }");
    std::string length, time, mass;
    r.ForEach(v, where, {"length", "time", "mass"}, [&](const std::string& k, const YAML::Node& x) {
      (k == "length" ? length : k == "time" ? time : mass) = r.String(x, where + "." + k);
    });
    if (length.empty() || time.empty() || mass.empty())
      r.Fail(v, where + " needs length, time and mass");
    return MakeLsDynaUnits(length, time, mass);
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    r.Fail(v, where + ": " + e.what());
  }
}

// `poses: FILE` or `poses: { file: FILE, format: F, map: MAP.yaml, seat: S, object: O }`.
RunSourceSpec ParseRunSource(const Reader& r, const YAML::Node& node, const std::string& key) {
  RunSourceSpec s;
  s.line = Reader::Line(node);
  if (!node.IsMap()) {
    s.file = r.File(node, key);
    return s;
  }
  bool have_file = false;
  r.ForEach(node, key, {"file", "format", "map", "seat", "object", "units"},
            [&](const std::string& k, const YAML::Node& v) {
              if (k == "units") {
                s.units = ParseDeckUnits(r, v, key + ".units");
              } else if (k == "file") {
                s.file = r.File(v, key + ".file");
                have_file = true;
              } else if (k == "format") {
                s.format = r.String(v, key + ".format");
              } else if (k == "map") {
                s.map = r.File(v, key + ".map");
              } else if (k == "seat") {
                s.seat = r.String(v, key + ".seat");
              } else {
                s.object = r.String(v, key + ".object");
              }
            });
  if (!have_file) r.Fail(node, key + " needs file: (the run's file or folder)");
  return s;
}

// `model: FILE` or `model: { file: FILE, geometry: DIR | [DIR, ...] }`.
ModelSourceSpec ParseModelSource(const Reader& r, const YAML::Node& node) {
  ModelSourceSpec m;
  m.line = Reader::Line(node);
  if (!node.IsMap()) {
    m.file = r.File(node, "model");
    return m;
  }
  bool have_file = false;
  r.ForEach(node, "model", {"file", "geometry", "units"},
            [&](const std::string& k, const YAML::Node& v) {
              if (k == "file") {
                m.file = r.File(v, "model.file");
                have_file = true;
              } else if (k == "units") {
                m.units = ParseDeckUnits(r, v, "model.units");
              } else if (v.IsSequence()) {
                for (const auto& d : v) m.geometry_dirs.push_back(r.File(d, "model.geometry"));
              } else {
                m.geometry_dirs.push_back(r.File(v, "model.geometry"));
              }
            });
  if (!have_file)
    r.Fail(node, "model needs file: (an OpenSim model, .osim, or an LS-DYNA keyword deck, .k)");
  if (IsKeywordDeckPath(m.file) && !m.units)
    r.Fail(node, "model: a keyword deck does not record its units; state them: model: { file: " +
                     m.file.filename().string() + ", units: mm-ms-kg }");
  if (!IsKeywordDeckPath(m.file) && m.units)
    r.Fail(node, "model.units goes with an LS-DYNA keyword deck (.k, .key, .dyn)");
  return m;
}

// position/bryant_deg pairs in `unit` metres-per-unit; applied after all keys are read.
struct Placement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  BryantAngles angles;
  Pose ToPose(double metres_per_unit) const {
    return Pose::FromBryant(position * metres_per_unit, angles);
  }
};

BryantAngles Degrees(const Eigen::Vector3d& v) {
  return {v.x() * kDegToRad, v.y() * kDegToRad, v.z() * kDegToRad};
}

std::vector<std::string_view> PresetViews() {
  const auto& names = CameraPresetNames();
  return {names.begin(), names.end()};
}

CameraKeySpec ParseCameraKey(const Reader& r, const YAML::Node& item, double unit,
                             const std::string& w, const std::vector<CameraKeySpec>& before) {
  CameraKeySpec key;
  key.line = Reader::Line(item);
  bool have_t = false;
  r.ForEach(item, w + "keys entry",
            {"t", "preset", "zoom", "azimuth_deg", "elevation_deg", "pan", "eye", "target"},
            [&](const std::string& k, const YAML::Node& v) {
              if (k == "t") {
                if (v.IsScalar() && !v.Scalar().empty() && v.Scalar().back() == '%') {
                  const auto percent = ParseDouble(v.Scalar().substr(0, v.Scalar().size() - 1));
                  if (!percent || *percent < 0 || *percent > 100)
                    r.Fail(v,
                           "t must be seconds or a percentage of the run from 0% to 100%, got '" +
                               v.Scalar() + "'");
                  key.t = *percent / 100;
                  key.t_is_fraction = true;
                } else {
                  key.t = r.Number(v, "t");
                }
                have_t = true;
              } else if (k == "preset") {
                key.preset = r.String(v, "preset");
                if (!IsOneOf(*key.preset, PresetViews()))
                  r.Fail(v, OneOfMessage("preset", *key.preset, PresetViews()));
              } else if (k == "zoom") {
                key.zoom = r.Positive(v, "zoom");
              } else if (k == "azimuth_deg") {
                key.azimuth_deg = r.Number(v, "azimuth_deg");
              } else if (k == "elevation_deg") {
                key.elevation_deg = r.Number(v, "elevation_deg");
                if (std::abs(*key.elevation_deg) > 90)
                  r.Fail(v, "elevation_deg must be within -90..90");
              } else if (k == "pan") {
                key.pan = r.Vector<2>(v, "pan");
              } else if (k == "eye") {
                key.eye = r.Vector<3>(v, "eye") * unit;
              } else {
                key.target = r.Vector<3>(v, "target") * unit;
              }
            });
  if (!have_t) r.Fail(item, "camera key without t (its simulation time, seconds)");
  if (!before.empty() && before.back().t_is_fraction != key.t_is_fraction)
    r.Fail(item, "camera keys give t all in seconds or all as percentages, not both");
  if (!before.empty() && !(key.t > before.back().t))
    r.Fail(item, "camera keys must have increasing t: " + item["t"].Scalar() +
                     " does not follow line " + std::to_string(before.back().line));
  if (static_cast<bool>(key.eye) != static_cast<bool>(key.target))
    r.Fail(item, "a camera key with eye needs target too (and the other way round)");
  return key;
}

// The camera map of a scene or a camera script; `where` names it in messages.
CameraSpec ParseCamera(const Reader& r, const YAML::Node& camera, double unit,
                       const std::string& where) {
  CameraSpec c;
  c.line = Reader::Line(camera);
  const std::string w = where + ".";
  r.ForEach(camera, where,
            {"preset", "projection", "zoom", "azimuth_deg", "elevation_deg", "pan", "eye", "target",
             "up", "fov_deg", "ortho_height", "fit", "bounds", "keys", "follow", "units"},
            [&](const std::string& k, const YAML::Node& v) {
              if (k == "follow") {
                FollowSpec f;
                f.line = Reader::Line(v);
                if (v.IsScalar()) {
                  f.segment = r.String(v, w + "follow");
                } else {
                  r.ForEach(v, w + "follow", {"segment", "point", "smoothing"},
                            [&](const std::string& fk, const YAML::Node& fv) {
                              if (fk == "segment")
                                f.segment = r.String(fv, w + "follow.segment");
                              else if (fk == "point")
                                f.point = r.Vector<3>(fv, w + "follow.point", "[x, y, z]") * unit;
                              else
                                f.smoothing = r.Within(fv, w + "follow.smoothing", 0, 1);
                            });
                  if (f.segment.empty())
                    r.Fail(v, w + "follow needs segment: (or is a segment's name)");
                }
                c.follow = f;
              } else if (k == "preset") {
                c.preset = r.String(v, w + "preset");
                if (!IsOneOf(c.preset, PresetViews()))
                  r.Fail(v, OneOfMessage(w + "preset", c.preset, PresetViews()));
              } else if (k == "projection") {
                c.perspective =
                    r.Choice<bool>(v, w + "projection", {{"ortho", false}, {"perspective", true}});
              } else if (k == "zoom") {
                c.zoom = r.Positive(v, w + "zoom");
              } else if (k == "azimuth_deg") {
                c.azimuth_deg = r.Number(v, w + "azimuth_deg");
              } else if (k == "elevation_deg") {
                c.elevation_deg = r.Number(v, w + "elevation_deg");
                if (std::abs(c.elevation_deg) > 90)
                  r.Fail(v, w + "elevation_deg must be within -90..90");
              } else if (k == "pan") {
                c.pan = r.Vector<2>(v, w + "pan");
              } else if (k == "eye") {
                c.eye = r.Vector<3>(v, w + "eye") * unit;
              } else if (k == "target") {
                c.target = r.Vector<3>(v, w + "target") * unit;
              } else if (k == "up") {
                c.up = r.Vector<3>(v, w + "up");
                if (c.up->norm() < 1e-12) r.Fail(v, w + "up must not be zero");
              } else if (k == "fov_deg") {
                c.fov_deg = r.Positive(v, w + "fov_deg");
                if (c.fov_deg >= 179) r.Fail(v, w + "fov_deg must be below 179");
              } else if (k == "ortho_height") {
                c.ortho_height = r.Positive(v, w + "ortho_height") * unit;
              } else if (k == "fit") {
                const CameraFit fit = r.Choice<CameraFit>(
                    v, w + "fit",
                    {{"animation", CameraFit::kAnimation}, {"initial", CameraFit::kInitial}});
                if (c.fit != CameraFit::kBounds) c.fit = fit;
                c.fit_given = true;
              } else if (k == "bounds") {
                if (!v.IsSequence() || v.size() != 2 || !v[0].IsSequence() || !v[1].IsSequence())
                  r.Fail(v, w + "bounds must be [[x, y, z], [x, y, z]] (two opposite corners)");
                const Eigen::Vector3d a = r.Vector<3>(v[0], w + "bounds") * unit;
                const Eigen::Vector3d b = r.Vector<3>(v[1], w + "bounds") * unit;
                c.bounds = Eigen::AlignedBox3d(a.cwiseMin(b), a.cwiseMax(b));
                if ((c.bounds.sizes().array() <= 0).all())
                  r.Fail(v, w + "bounds is a single point");
                c.fit = CameraFit::kBounds;
                c.fit_given = true;
              } else if (k == "keys") {
                if (!v.IsSequence() || v.size() == 0)
                  r.Fail(v, w + "keys must be a list of { t: SECONDS, ... }");
                for (const auto& item : v)
                  c.keys.push_back(ParseCameraKey(r, item, unit, w, c.keys));
              }
              // `units` was applied by the caller.
            });
  if (c.target && !c.eye) r.Fail(camera, w + "target needs " + w + "eye (the explicit camera)");
  if (c.eye && !c.target) r.Fail(camera, w + "eye needs " + w + "target (the explicit camera)");
  if (c.eye && (*c.eye - *c.target).norm() < 1e-9)
    r.Fail(camera, w + "eye and " + w + "target are the same point");
  // Keys are all dials or all explicit eyes: the two do not interpolate into each other.
  const bool explicit_path = c.Explicit() || (!c.keys.empty() && c.keys[0].eye);
  for (const auto& key : c.keys) {
    const bool dials = key.preset || key.azimuth_deg || key.elevation_deg || key.zoom || key.pan;
    if ((explicit_path && dials) || (!explicit_path && key.eye))
      throw Error(r.name(), key.line,
                  "camera keys mix explicit eye/target with presets and dials; use one kind");
  }
  return c;
}

}  // namespace

const std::vector<std::string>& CameraPresetNames() {
  static const std::vector<std::string> names = {"side", "right", "front", "rear", "top", "iso"};
  return names;
}

CameraSpec LoadCameraScript(const std::filesystem::path& path, double metres_per_unit) {
  const Reader r(path);
  double unit = metres_per_unit;
  if (const YAML::Node units = r.root()["units"]; units.IsDefined())
    unit = r.LengthUnit(units, "units");
  CameraSpec c = ParseCamera(r, r.root(), unit, "the camera script");
  c.file = path;
  return c;
}

OccupantSpec LoadOccupant(const std::filesystem::path& path) {
  const Reader r(path);
  OccupantSpec occupant;
  occupant.file = path;
  double metres_per_unit = 1;
  bool have_units = false;
  YAML::Node segments;
  bool have_segments = false;
  r.ForEach(r.root(), "the occupant", {"units", "segments", "name", "description"},
            [&](const std::string& key, const YAML::Node& value) {
              if (key == "units") {
                metres_per_unit = r.LengthUnit(value, "units");
                have_units = true;
              } else if (key == "segments") {
                segments = value;
                have_segments = true;
              } else {
                r.String(value, key);
              }
            });
  if (!have_units)
    r.Fail(r.root(), "missing key 'units' (the geometry length unit: " +
                         std::string(LengthUnitNames()) + ")");
  if (!have_segments) r.Fail(r.root(), "missing key 'segments'");
  if (!segments.IsMap() || segments.size() == 0)
    r.Fail(segments, "segments must be a map of segment name -> { geometry: FILE, ... }");
  for (const auto& entry : segments) {
    SegmentSpec seg;
    seg.name = r.Key(entry.first);
    seg.line = Reader::Line(entry.first);
    seg.metres_per_unit = metres_per_unit;
    Placement placement;
    bool have_geometry = false;
    const std::string where = "segment '" + seg.name + "'";
    r.ForEach(entry.second, where, {"geometry", "color", "position", "bryant_deg"},
              [&](const std::string& key, const YAML::Node& value) {
                if (key == "geometry") {
                  seg.geometry = r.File(value, "geometry");
                  have_geometry = true;
                } else if (key == "color") {
                  seg.color = r.Color(value, "color");
                } else if (key == "position") {
                  placement.position = r.Vector<3>(value, "position");
                } else if (key == "bryant_deg") {
                  placement.angles = Degrees(r.Vector<3>(value, "bryant_deg"));
                }
              });
    if (!have_geometry) r.Fail(entry.first, where + " has no geometry");
    seg.offset = placement.ToPose(metres_per_unit);
    occupant.segments.push_back(std::move(seg));
  }
  return occupant;
}

SceneSpec SceneOfDeck(const std::filesystem::path& deck, const std::filesystem::path& run,
                      const LsDynaUnits& units) {
  SceneSpec scene;
  scene.file = deck;
  scene.camera.file = deck;
  scene.camera.preset = "iso";
  scene.model = ModelSourceSpec{deck, {}, 0, units};
  scene.poses.file = run;
  scene.poses.units = units;
  if (const std::optional<Unit> u = ParseUnit(units.length);
      u && u->quantity == Quantity::kLength) {
    scene.units = units.length;
    scene.metres_per_unit = u->to_si;
  }
  return scene;
}

namespace {

// `force_scale: 500 lbf per in` (a number, a force unit, "per", an optional number and a
// length unit): the force drawn as one length.
ForceScaleSpec ParseForceScale(const Reader& r, const YAML::Node& v) {
  const std::string text = r.String(v, "force_scale");
  auto why = [](const std::string& what) {
    return "force_scale: " + what +
           " (write it as a force per length, e.g. '500 lbf per in' or '2 kN per cm')";
  };
  const std::size_t per = text.find(" per ");
  if (per == std::string::npos) r.Fail(v, why("'" + text + "' has no ' per '"));
  // A number and a unit: "500 lbf", "1 in", "in".
  auto quantity = [&](std::string part, bool number_needed, Quantity want, const char* what) {
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    double value = 1;
    const char* begin = part.data();
    const char* end = part.data() + part.size();
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc()) {
      if (number_needed) r.Fail(v, why("'" + part + "' does not start with a number"));
      value = 1;
    } else {
      begin = ptr;
    }
    std::string unit_name(begin, end);
    unit_name.erase(0, unit_name.find_first_not_of(' '));
    const auto u = ParseUnit(unit_name);
    if (!std::isfinite(value) || !(value > 0))
      r.Fail(v, why("'" + part + "' is not a positive " + what));
    if (!u || u->quantity != want)
      r.Fail(v, why("'" + unit_name + "' is not a unit of " + what + " (one of " + UnitNames(want) +
                    ")"));
    return std::tuple<double, std::string, double>{value, unit_name, u->to_si};
  };
  const auto [force, force_unit, force_si] =
      quantity(text.substr(0, per), true, Quantity::kForce, "force");
  const auto [length, length_unit, length_si] =
      quantity(text.substr(per + 5), false, Quantity::kLength, "length");
  (void)length_unit;
  ForceScaleSpec s;
  s.force = force;
  s.force_unit = force_unit;
  s.force_to_si = force_si;
  s.metres_per_newton = length * length_si / (force * force_si);
  s.line = Reader::Line(v);
  return s;
}

}  // namespace

SceneSpec LoadScene(const std::filesystem::path& path) {
  const Reader r(path);
  SceneSpec scene;
  scene.file = path;
  YAML::Node objects, occupant_node, grid_node;
  bool have_poses = false, have_occupant = false, have_grid = false;
  r.ForEach(
      r.root(), "the scene",
      {"poses",  "sled",       "occupant", "units",   "objects", "seat2",
       "view",   "camera",     "output",   "overlay", "points",  "segments_from_markers",
       "traces", "belts",      "model",    "panel",   "compare", "tiles",
       "forces", "force_scale"},
      [&](const std::string& key, const YAML::Node& value) {
        if (key == "poses") {
          scene.poses = ParseRunSource(r, value, "poses");
          have_poses = true;
        } else if (key == "tiles") {
          TilesSpec t;
          t.line = Reader::Line(value);
          bool have_views = false;
          r.ForEach(
              value, "tiles", {"layout", "views"}, [&](const std::string& k, const YAML::Node& v) {
                if (k == "layout") {
                  const std::string layout = r.String(v, "tiles.layout");
                  if (layout == "1x2" || layout == "2x1" || layout == "2x2") {
                    t.columns = layout[0] - '0';
                    t.rows = layout[2] - '0';
                  } else {
                    r.Fail(v, "tiles.layout must be one of 1x2, 2x1, 2x2 (columns x rows), got '" +
                                  layout + "'");
                  }
                } else {
                  have_views = true;
                  if (!v.IsSequence() || v.size() == 0)
                    r.Fail(v,
                           "tiles.views must be a list of { preset, mode, zoom, azimuth_deg, "
                           "elevation_deg, projection, label }");
                  for (const YAML::Node& item : v) {
                    TileSpec view;
                    view.line = Reader::Line(item);
                    if (item.IsScalar()) {
                      view.preset = r.String(item, "tiles.views");
                    } else {
                      r.ForEach(item, "tiles.views entry",
                                {"preset", "mode", "zoom", "azimuth_deg", "elevation_deg",
                                 "projection", "label"},
                                [&](const std::string& vk, const YAML::Node& vv) {
                                  if (vk == "preset")
                                    view.preset = r.String(vv, "tiles.views.preset");
                                  else if (vk == "mode")
                                    view.mode = r.Choice<ViewMode>(
                                        vv, "tiles.views.mode",
                                        {{"shaded", ViewMode::kShaded},
                                         {"wireframe", ViewMode::kWireframe},
                                         {"hidden-line", ViewMode::kHiddenLine}});
                                  else if (vk == "zoom")
                                    view.zoom = r.Positive(vv, "tiles.views.zoom");
                                  else if (vk == "azimuth_deg")
                                    view.azimuth_deg = r.Number(vv, "tiles.views.azimuth_deg");
                                  else if (vk == "elevation_deg")
                                    view.elevation_deg =
                                        r.Within(vv, "tiles.views.elevation_deg", -90, 90);
                                  else if (vk == "projection")
                                    view.perspective =
                                        r.Choice<bool>(vv, "tiles.views.projection",
                                                       {{"ortho", false}, {"perspective", true}});
                                  else
                                    view.label = r.String(vv, "tiles.views.label");
                                });
                    }
                    if (view.preset && !IsOneOf(*view.preset, PresetViews()))
                      r.Fail(item, OneOfMessage("tiles.views.preset", *view.preset, PresetViews()));
                    t.views.push_back(view);
                  }
                }
              });
          if (!have_views) r.Fail(value, "tiles needs views: (one per tile)");
          if (static_cast<int>(t.views.size()) != t.columns * t.rows)
            r.Fail(value, "tiles: a " + std::to_string(t.columns) + "x" + std::to_string(t.rows) +
                              " layout needs " + std::to_string(t.columns * t.rows) +
                              " views, got " + std::to_string(t.views.size()));
          scene.tiles = t;
        } else if (key == "compare") {
          CompareSpec c;
          c.line = Reader::Line(value);
          bool have_run = false;
          r.ForEach(
              value, "compare", {"run", "style", "alpha", "color", "label", "label_main"},
              [&](const std::string& k, const YAML::Node& v) {
                if (k == "run") {
                  c.run = ParseRunSource(r, v, "compare.run");
                  have_run = true;
                } else if (k == "style") {
                  c.tiles = r.Choice<bool>(v, "compare.style", {{"ghost", false}, {"tiles", true}});
                } else if (k == "alpha") {
                  c.alpha = r.Within(v, "compare.alpha", 0.05, 0.95);
                } else if (k == "color") {
                  c.color = r.Color(v, "compare.color");
                } else if (k == "label") {
                  c.label = r.String(v, "compare.label");
                } else {
                  c.label_main = r.String(v, "compare.label_main");
                }
              });
          if (!have_run)
            r.Fail(value, "compare needs run: (the run file or folder to draw as a ghost)");
          if (c.tiles && c.line > 0 && r.root()["tiles"].IsDefined())
            r.Fail(value, "compare.style tiles makes its own two tiles: not with tiles:");
          scene.compare = c;
        } else if (key == "force_scale") {
          scene.force_scale = ParseForceScale(r, value);
        } else if (key == "sled") {
          scene.sled = r.File(value, "sled");
        } else if (key == "occupant") {
          occupant_node = value;
          have_occupant = true;
        } else if (key == "model") {
          scene.model = ParseModelSource(r, value);
        } else if (key == "units") {
          scene.metres_per_unit = r.LengthUnit(value, "units");
          scene.units = value.Scalar();
        } else if (key == "objects") {
          if (!value.IsSequence())
            r.Fail(value, "objects must be a list of { name, geometry, ... }");
          objects = value;
        } else if (key == "view") {
          r.ForEach(
              value, "view", {"mode", "ref", "grid", "background"},
              [&](const std::string& k, const YAML::Node& v) {
                if (k == "mode")
                  scene.view.mode = r.Choice<ViewMode>(v, "view.mode",
                                                       {{"shaded", ViewMode::kShaded},
                                                        {"wireframe", ViewMode::kWireframe},
                                                        {"hidden-line", ViewMode::kHiddenLine}});
                else if (k == "ref")
                  scene.view.ref = r.Choice<RefFrame>(
                      v, "view.ref", {{"sled", RefFrame::kSled}, {"ground", RefFrame::kGround}});
                else if (k == "grid")
                  grid_node = v, have_grid = true;
                else
                  scene.view.background = r.Color(v, "view.background");
              });
        } else if (key == "camera" || key == "seat2" || key == "points" ||
                   key == "segments_from_markers" || key == "traces" || key == "belts" ||
                   key == "panel" || key == "forces") {
          // Lengths in these are read after `units` is known.
        } else if (key == "output") {
          r.ForEach(value, "output", {"size", "fps", "slowdown", "crf", "preset", "antialias"},
                    [&](const std::string& k, const YAML::Node& v) {
                      OutputSpec& o = scene.output;
                      if (k == "size") {
                        if (!v.IsSequence() || v.size() != 2)
                          r.Fail(v, "output.size must be [width, height] in pixels");
                        o.width = r.Integer(v[0], "output.size width", 16, 8192);
                        o.height = r.Integer(v[1], "output.size height", 16, 8192);
                      } else if (k == "fps") {
                        o.fps = r.Integer(v, "output.fps", 1, 240);
                      } else if (k == "slowdown") {
                        o.slowdown = r.Positive(v, "output.slowdown");
                      } else if (k == "crf") {
                        o.crf = r.Integer(v, "output.crf", 0, 51);
                      } else if (k == "preset") {
                        o.preset = r.String(v, "output.preset");
                      } else {
                        o.antialias = r.Bool(v, "output.antialias");
                      }
                    });
        } else if (key == "overlay") {
          r.ForEach(value, "overlay", {"time", "time_format", "time_unit", "title", "frame"},
                    [&](const std::string& k, const YAML::Node& v) {
                      OverlaySpec& o = scene.overlay;
                      if (k == "time") {
                        o.time = r.Bool(v, "overlay.time");
                      } else if (k == "time_format") {
                        o.time_format = r.String(v, "overlay.time_format");
                        o.time_format_line = Reader::Line(v);
                      } else if (k == "time_unit") {
                        o.time_unit = r.Choice<std::string>(v, "overlay.time_unit",
                                                            {{"s", "s"}, {"ms", "ms"}});
                      } else if (k == "frame") {
                        o.frame = r.Bool(v, "overlay.frame");
                      } else {
                        o.title = r.String(v, "overlay.title");
                      }
                    });
        }
      });

  if (!have_poses && !scene.model)
    r.Fail(r.root(), "missing key 'poses' (the run: a pose CSV, a run folder or a test file)");
  const bool deck = scene.model && IsKeywordDeckPath(scene.model->file);
  if (!have_poses && deck)
    r.Fail(r.root(),
           "missing key 'poses': a keyword deck is moved by its binout (or nodout, rbdout)");
  if (have_occupant && scene.model)
    r.Fail(occupant_node, "give occupant or model (an OpenSim model's bodies), not both");
  if (have_occupant) scene.occupant = LoadOccupant(r.File(occupant_node, "occupant"));
  // An OpenSim model's bodies become the occupant here; a deck's parts are read with the
  // run (pipeline/scene_setup.cpp), and its units are the run's unless the run states its own.
  if (scene.model && !deck) UseModelGeometry(*scene.model, &scene);
  if (deck && !scene.poses.units) scene.poses.units = scene.model->units;

  const double unit = scene.metres_per_unit;
  if (const YAML::Node points = r.root()["points"]; points.IsDefined()) {
    PointsSpec p;
    p.line = Reader::Line(points);
    if (points.IsMap()) {
      r.ForEach(points, "points", {"names", "size", "color", "frame", "source"},
                [&](const std::string& k, const YAML::Node& v) {
                  if (k == "source") {
                    p.source = ParseRunSource(r, v, "points.source");
                  } else if (k == "names") {
                    if (v.IsScalar() && v.Scalar() == "all") return;
                    if (!v.IsSequence() || v.size() == 0)
                      r.Fail(v, "points.names must be all or a list of point names");
                    for (const auto& n : v) p.names.push_back(r.String(n, "points.names"));
                  } else if (k == "size") {
                    p.size = r.Positive(v, "points.size") * unit;
                  } else if (k == "color") {
                    p.color = r.Color(v, "points.color");
                  } else {
                    p.frame = r.Choice<RefFrame>(
                        v, "points.frame",
                        {{"sled", RefFrame::kSled}, {"ground", RefFrame::kGround}});
                  }
                });
    } else if (!r.Bool(points, "points")) {
      p.line = -1;
    }
    if (p.line >= 0) scene.points = p;
  }
  if (const YAML::Node from = r.root()["segments_from_markers"]; from.IsDefined()) {
    if (!from.IsMap() || from.size() == 0)
      r.Fail(from,
             "segments_from_markers must map segment names to lists of three or more markers");
    for (const auto& entry : from) {
      const std::string seg = r.Key(entry.first);
      const YAML::Node v = entry.second;
      for (const MarkerSegmentSpec& before : scene.segments_from_markers)
        if (before.segment == seg)
          r.Fail(entry.first, "segments_from_markers: segment '" + seg + "' repeats line " +
                                  std::to_string(before.line));
      MarkerSegmentSpec m;
      m.segment = seg;
      m.line = Reader::Line(v);
      const std::string w = "segments_from_markers." + seg;
      auto markers = [&](const YAML::Node& list) {
        if (!list.IsSequence() || list.size() < 3)
          r.Fail(list, w + " needs a list of three or more marker names");
        for (const auto& n : list) m.markers.push_back(r.String(n, w));
      };
      if (v.IsSequence()) {
        markers(v);
      } else if (v.IsMap()) {
        Placement place;
        bool placed = false;
        r.ForEach(v, w, {"markers", "reference_time", "position", "bryant_deg"},
                  [&](const std::string& k, const YAML::Node& x) {
                    if (k == "markers") {
                      markers(x);
                    } else if (k == "reference_time") {
                      m.reference_time = r.Number(x, w + ".reference_time");
                    } else if (k == "position") {
                      place.position = r.Vector<3>(x, w + ".position", "[x, y, z]");
                      placed = true;
                    } else {
                      place.angles = Degrees(r.Vector<3>(x, w + ".bryant_deg", "[x, y, z]"));
                      placed = true;
                    }
                  });
        if (m.markers.empty()) r.Fail(v, w + " needs markers: (three or more marker names)");
        if (placed) m.reference_pose = place.ToPose(unit);
      } else {
        r.Fail(v, w + " needs a list of three or more marker names or { markers, reference_time, "
                      "position, bryant_deg }");
      }
      scene.segments_from_markers.push_back(std::move(m));
    }
  }
  if (const YAML::Node traces = r.root()["traces"]; traces.IsDefined()) {
    if (!traces.IsSequence())
      r.Fail(traces,
             "traces must be a list of { segment, point, trail, color, width } or "
             "{ marker, ... }");
    for (const YAML::Node& item : traces) {
      TraceSpec t;
      t.line = Reader::Line(item);
      const std::string w = "traces entry";
      r.ForEach(item, w, {"segment", "point", "marker", "trail", "color", "width"},
                [&](const std::string& k, const YAML::Node& v) {
                  if (k == "segment")
                    t.segment = r.String(v, "traces.segment");
                  else if (k == "point")
                    t.point = r.Vector<3>(v, "traces.point", "[x, y, z]") * unit;
                  else if (k == "marker")
                    t.marker = r.String(v, "traces.marker");
                  else if (k == "trail")
                    t.trail = r.Positive(v, "traces.trail");
                  else if (k == "color")
                    t.color = r.Color(v, "traces.color");
                  else
                    t.width = r.Within(v, "traces.width", 0.5, 20);
                });
      if (t.segment.empty() == t.marker.empty())
        r.Fail(item,
               "a traces entry needs segment: (with an optional point:) or marker:, not "
               "both");
      if (!t.marker.empty() && item["point"].IsDefined())
        r.Fail(item["point"], "traces.point is a point of a segment: a marker needs none");
      scene.traces.push_back(t);
    }
  }
  if (const YAML::Node belts = r.root()["belts"]; belts.IsDefined()) {
    if (!belts.IsSequence())
      r.Fail(belts, "belts must be a list of { name, path, width, color, tension, tension_full }");
    for (const YAML::Node& item : belts) {
      BeltSpec b;
      b.line = Reader::Line(item);
      r.ForEach(
          item, "belts entry", {"name", "path", "width", "color", "tension", "tension_full"},
          [&](const std::string& k, const YAML::Node& v) {
            if (k == "name") {
              b.name = r.String(v, "belts.name");
            } else if (k == "path") {
              if (!v.IsSequence() || v.size() < 2)
                r.Fail(v,
                       "belts.path must be a list of two or more points: { sled: [x, y, z] }, "
                       "{ ground: [x, y, z] } or { segment: NAME, point: [x, y, z] }");
              for (const YAML::Node& pv : v) {
                BeltSpec::PathPoint pp;
                pp.line = Reader::Line(pv);
                int kinds = 0;
                r.ForEach(pv, "belts.path point", {"sled", "ground", "segment", "point"},
                          [&](const std::string& pk, const YAML::Node& pn) {
                            if (pk == "sled" || pk == "ground") {
                              ++kinds;
                              pp.on = pk == "sled" ? BeltSpec::PathPoint::On::kSled
                                                   : BeltSpec::PathPoint::On::kGround;
                              pp.point = r.Vector<3>(pn, "belts.path." + pk, "[x, y, z]") * unit;
                            } else if (pk == "segment") {
                              ++kinds;
                              pp.on = BeltSpec::PathPoint::On::kSegment;
                              pp.segment = r.String(pn, "belts.path.segment");
                            } else {
                              pp.point = r.Vector<3>(pn, "belts.path.point", "[x, y, z]") * unit;
                            }
                          });
                if (kinds != 1)
                  r.Fail(pv,
                         "a belts.path point is one of { sled: [x, y, z] }, { ground: [x, y, z] } "
                         "or { segment: NAME, point: [x, y, z] }");
                if (pp.on != BeltSpec::PathPoint::On::kSegment && pv["point"].IsDefined())
                  r.Fail(pv["point"], "belts.path.point goes with segment:, not with an anchor");
                b.path.push_back(pp);
              }
            } else if (k == "width") {
              b.width = r.Positive(v, "belts.width") * unit;
            } else if (k == "color") {
              b.color = r.Color(v, "belts.color");
            } else if (k == "tension") {
              b.tension = r.String(v, "belts.tension");
            } else {
              // A force: a number in newtons, or "3000 lbf".
              const std::string text = r.String(v, "belts.tension_full");
              double value = 0;
              const char* end = text.data() + text.size();
              const auto [ptr, ec] = std::from_chars(text.data(), end, value);
              std::string unit_name(ptr, end);
              unit_name.erase(0, unit_name.find_first_not_of(' '));
              const auto u = unit_name.empty() ? std::optional<Unit>(Unit{Quantity::kForce, 1})
                                               : ParseUnit(unit_name);
              if (ec != std::errc() || !(value > 0) || !u || u->quantity != Quantity::kForce)
                r.Fail(v,
                       "belts.tension_full must be a positive force: newtons, or a number and "
                       "a unit such as '3000 lbf' or '12 kN'");
              b.tension_full = value * u->to_si;
            }
          });
      if (b.path.empty()) r.Fail(item, "a belts entry needs path:");
      if (b.tension_full && b.tension.empty())
        r.Fail(item["tension_full"], "belts.tension_full goes with tension: (a channel name)");
      if (b.name.empty()) b.name = "belt " + std::to_string(scene.belts.size() + 1);
      scene.belts.push_back(std::move(b));
    }
  }
  if (const YAML::Node forces = r.root()["forces"]; forces.IsDefined()) {
    if (!forces.IsSequence())
      r.Fail(forces,
             "forces must be a list of { contact }, { belt } or { force, direction } / "
             "{ components } at { segment, point }, { sled } or { ground }");
    for (const YAML::Node& item : forces) {
      ForceSpec f;
      f.line = Reader::Line(item);
      int kinds = 0, places = 0;
      bool have_direction = false;
      r.ForEach(item, "forces entry",
                {"contact", "y", "belt", "force", "direction", "components", "segment", "point",
                 "sled", "ground", "pull", "color"},
                [&](const std::string& k, const YAML::Node& v) {
                  if (k == "contact") {
                    f.kind = ForceSpec::Kind::kContact, ++kinds;
                    f.contact = r.String(v, "forces.contact");
                  } else if (k == "belt") {
                    f.kind = ForceSpec::Kind::kBelt, ++kinds;
                    f.belt = r.String(v, "forces.belt");
                  } else if (k == "force") {
                    f.kind = ForceSpec::Kind::kChannels, ++kinds;
                    f.force = r.String(v, "forces.force");
                  } else if (k == "components") {
                    f.kind = ForceSpec::Kind::kChannels, ++kinds;
                    if (!v.IsSequence() || (v.size() != 2 && v.size() != 3))
                      r.Fail(v, "forces.components must be [x, z] or [x, y, z] channel names");
                    for (const YAML::Node& n : v)
                      f.components.push_back(r.String(n, "forces.components"));
                  } else if (k == "y") {
                    f.y = r.Number(v, "forces.y") * unit;
                  } else if (k == "direction") {
                    f.direction = r.Vector<3>(v, "forces.direction", "[x, y, z]");
                    if (!(f.direction.norm() > 0))
                      r.Fail(v, "forces.direction must not be [0, 0, 0]");
                    f.direction.normalize();
                    have_direction = true;
                  } else if (k == "segment") {
                    ++places;
                    f.at.on = BeltSpec::PathPoint::On::kSegment;
                    f.at.segment = r.String(v, "forces.segment");
                  } else if (k == "point") {
                    f.at.point = r.Vector<3>(v, "forces.point", "[x, y, z]") * unit;
                  } else if (k == "sled" || k == "ground") {
                    ++places;
                    f.at.on = k == "sled" ? BeltSpec::PathPoint::On::kSled
                                          : BeltSpec::PathPoint::On::kGround;
                    f.at.point = r.Vector<3>(v, "forces." + k, "[x, y, z]") * unit;
                  } else if (k == "pull") {
                    f.pull = r.Bool(v, "forces.pull");
                  } else {
                    f.color = r.Color(v, "forces.color");
                  }
                });
      f.at.line = f.line;
      if (kinds != 1)
        r.Fail(item,
               "a forces entry needs one of contact:, belt:, force: (with direction:) or "
               "components:");
      const bool channels = f.kind == ForceSpec::Kind::kChannels;
      if (channels && places != 1)
        r.Fail(item,
               "forces: channels need their point of action: { segment: NAME, point: [x, y, z] }, "
               "sled: [x, y, z] or ground: [x, y, z]");
      if (!channels && places > 0)
        r.Fail(item, std::string("forces: a ") + (f.belt.empty() ? "contact" : "belt") +
                         " has its own point of action (no segment:, sled: or ground:)");
      if (!f.force.empty() && !have_direction)
        r.Fail(item, "forces.force needs direction: [x, y, z] (in the point's frame)");
      if (f.force.empty() && have_direction)
        r.Fail(item["direction"], "forces.direction goes with force: (a magnitude channel)");
      if (item["point"].IsDefined() && f.at.on != BeltSpec::PathPoint::On::kSegment)
        r.Fail(item["point"], "forces.point goes with segment: (a point in that segment's frame)");
      if (item["y"].IsDefined() && f.kind != ForceSpec::Kind::kContact)
        r.Fail(item["y"], "forces.y is a contact's lateral place (goes with contact:)");
      scene.forces.push_back(std::move(f));
    }
    if (!scene.force_scale)
      r.Fail(forces, "forces need force_scale: (e.g. '500 lbf per in': the force of one length)");
  }
  if (const YAML::Node panel = r.root()["panel"]; panel.IsDefined()) {
    PanelSpec p;
    p.line = Reader::Line(panel);
    bool have_plots = false;
    r.ForEach(
        panel, "panel", {"side", "size", "plots", "source"},
        [&](const std::string& k, const YAML::Node& v) {
          if (k == "source") {
            p.source = ParseRunSource(r, v, "panel.source");
          } else if (k == "side") {
            p.right = r.Choice<bool>(v, "panel.side", {{"right", true}, {"bottom", false}});
          } else if (k == "size") {
            p.size = r.Within(v, "panel.size", 0.2, 0.7);
          } else {
            have_plots = true;
            if (!v.IsSequence() || v.size() < 1 || v.size() > 4)
              r.Fail(v,
                     "panel.plots must be a list of 1 to 4 plots (a channel name, or { channels, "
                     "title, cfc, hic_window })");
            for (const YAML::Node& item : v) {
              PanelPlotSpec plot;
              plot.line = Reader::Line(item);
              if (item.IsScalar()) {
                plot.channels.push_back(r.String(item, "panel.plots"));
              } else {
                r.ForEach(
                    item, "panel.plots entry", {"channels", "title", "cfc", "hic_window"},
                    [&](const std::string& pk, const YAML::Node& pv) {
                      if (pk == "channels") {
                        if (pv.IsScalar()) {
                          plot.channels.push_back(r.String(pv, "panel.plots.channels"));
                          return;
                        }
                        if (!pv.IsSequence() || pv.size() == 0)
                          r.Fail(pv,
                                 "panel.plots.channels must be a channel name or a list "
                                 "of them");
                        for (const auto& n : pv)
                          plot.channels.push_back(r.String(n, "panel.plots.channels"));
                      } else if (pk == "title") {
                        plot.title = r.String(pv, "panel.plots.title");
                      } else if (pk == "cfc") {
                        plot.cfc = r.Choice<int>(
                            pv, "panel.plots.cfc",
                            {{"0", 0}, {"60", 60}, {"180", 180}, {"600", 600}, {"1000", 1000}});
                      } else {
                        plot.hic_window = r.NonNegative(pv, "panel.plots.hic_window");
                      }
                    });
                if (plot.channels.empty()) r.Fail(item, "a panel plot needs channels:");
              }
              p.plots.push_back(std::move(plot));
            }
          }
        });
    if (!have_plots) r.Fail(panel, "panel needs plots: (1 to 4 channel plots)");
    scene.panel = std::move(p);
  }
  if (const YAML::Node camera = r.root()["camera"]; camera.IsDefined())
    scene.camera = ParseCamera(r, camera, unit, "camera");
  scene.camera.file = path;

  if (have_grid) {
    if (grid_node.IsMap()) {
      r.ForEach(grid_node, "view.grid", {"spacing", "z"},
                [&](const std::string& k, const YAML::Node& v) {
                  if (k == "spacing")
                    scene.view.grid_spacing = r.Positive(v, "view.grid.spacing") * unit;
                  else
                    scene.view.grid_z = r.Number(v, "view.grid.z") * unit;
                });
    } else {
      scene.view.grid = r.Bool(grid_node, "view.grid");
    }
  }
  if (const YAML::Node seat2 = r.root()["seat2"]; seat2.IsDefined()) {
    Seat2Spec s2;
    if (seat2.IsMap()) {
      r.ForEach(seat2, "seat2", {"row_pitch"}, [&](const std::string&, const YAML::Node& v) {
        s2.row_pitch = r.Positive(v, "seat2.row_pitch") * unit;
      });
      scene.seat2 = s2;
    } else if (r.Bool(seat2, "seat2")) {
      scene.seat2 = s2;
    }
  }

  for (const auto& item : objects) {
    ObjectSpec object;
    object.line = Reader::Line(item);
    object.metres_per_unit = unit;
    Placement placement;
    bool have_geometry = false;
    const std::string where = "objects entry at line " + std::to_string(object.line);
    r.ForEach(item, where,
              {"name", "geometry", "attach", "segment", "position", "bryant_deg", "color", "units",
               "row"},
              [&](const std::string& k, const YAML::Node& v) {
                if (k == "name") {
                  object.name = r.String(v, "name");
                } else if (k == "geometry") {
                  object.geometry = r.File(v, "geometry");
                  have_geometry = true;
                } else if (k == "attach") {
                  object.attach = r.Choice<Attach>(
                      v, "attach", {{"sled", Attach::kSled}, {"ground", Attach::kGround}});
                  if (item["segment"].IsDefined())
                    r.Fail(v, where + ": attach and segment exclude each other");
                } else if (k == "segment") {
                  object.segment = r.String(v, "segment");
                } else if (k == "position") {
                  placement.position = r.Vector<3>(v, "position");
                } else if (k == "bryant_deg") {
                  placement.angles = Degrees(r.Vector<3>(v, "bryant_deg"));
                } else if (k == "color") {
                  object.color = r.Color(v, "color");
                } else if (k == "row") {
                  object.row = r.Bool(v, "row");
                } else {
                  object.metres_per_unit = r.LengthUnit(v, "units");
                }
              });
    if (!have_geometry) r.Fail(item, where + " has no geometry");
    if (object.name.empty()) object.name = object.geometry.stem().string();
    // The object's units apply to its geometry and its position alike.
    object.placement = placement.ToPose(object.metres_per_unit);
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

}  // namespace crashreel
