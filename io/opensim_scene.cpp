#include "io/opensim_scene.hpp"

namespace crashreel {

OccupantSpec OccupantOfModel(const OsimModel& model) {
  OccupantSpec occupant;
  occupant.file = model.file;
  for (const OsimGeometry& g : model.geometry) {
    if (g.body == 0 || g.path.empty()) continue;
    SegmentSpec seg;
    seg.name = model.tree.bodies()[g.body];
    seg.geometry = g.path;
    seg.color = g.color;
    seg.offset = g.X_BodyGeometry;  // body-local: stays in the body's frame
    seg.scale = g.scale;
    seg.line = g.line;
    occupant.segments.push_back(std::move(seg));
  }
  return occupant;
}

std::vector<ObjectSpec> GroundObjectsOfModel(const OsimModel& model) {
  std::vector<ObjectSpec> objects;
  for (const OsimGeometry& g : model.geometry) {
    if (g.body != 0 || g.path.empty()) continue;
    ObjectSpec o;
    o.name = "ground " + (g.name.empty() ? g.path.stem().string() : g.name);
    o.geometry = g.path;
    o.attach = Attach::kGround;
    // OpenSim's ground frame placed in crashreel's ground.
    o.placement = OpenSimToSaePose() * g.X_BodyGeometry;
    o.color = g.color;
    o.scale = g.scale;
    o.line = g.line;
    objects.push_back(std::move(o));
  }
  return objects;
}

void UseModelGeometry(const ModelSourceSpec& source, SceneSpec* scene) {
  OsimReadOptions options;
  options.geometry_dirs = source.geometry_dirs;
  const OsimModel model = ReadOsimModel(source.file, options);
  scene->occupant = OccupantOfModel(model);
  for (ObjectSpec& o : GroundObjectsOfModel(model)) scene->objects.push_back(std::move(o));
  for (std::string& w : MissingGeometryWarnings(model)) scene->warnings.push_back(std::move(w));
}

SceneSpec SceneOfModel(const std::filesystem::path& model,
                       const std::optional<std::filesystem::path>& motion) {
  SceneSpec scene;
  scene.file = model;
  scene.camera.file = model;
  scene.model = ModelSourceSpec{model, {}, 0, std::nullopt};
  if (motion) scene.poses.file = *motion;
  UseModelGeometry(*scene.model, &scene);
  return scene;
}

}  // namespace crashreel
