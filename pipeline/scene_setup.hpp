#pragma once
/// @file
/// From a scene file to what the renderer needs: tracks and geometry loaded and checked against
/// each other, the render model, the timeline of frames and the fitted camera. This is where
/// the peers io and render meet.

#include <filesystem>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "render/scene.hpp"

namespace crashreel::pipeline {

/// Frame k shows t0 + k / (fps * slowdown); a movie has floor((t_end - t0) fps slowdown) + 1.
struct Timeline {
  double start = 0;
  double end = 0;
  double frames_per_second_of_sim = 30;  ///< fps * slowdown
  std::int64_t FrameCount() const;
  double TimeOf(std::int64_t frame) const {
    return start + static_cast<double>(frame) / frames_per_second_of_sim;
  }
};

struct GeometryInfo {
  std::string body;
  std::filesystem::path file;
  std::string format;
  std::size_t triangles = 0, polygons = 0, lines = 0, vertices = 0;
  Eigen::AlignedBox3d bounds;  ///< in its own frame, metres
};

struct LoadedScene {
  SceneSpec spec;
  /// What the scene's poses file holds (channels and events too). When the scene draws all
  /// of its points and traces none, the points have moved to model.points (run.points is
  /// empty): a binout's nodes are not held twice.
  crashreel::Run run;
  render::Model model;
  std::vector<Mesh> meshes;
  std::vector<GeometryInfo> geometry;
  std::vector<std::string> warnings;
  /// What the loading did that a user should see (segments fitted to markers and how well).
  std::vector<std::string> notes;
  TimeRange range;  ///< the run: times every occupant segment has poses for

  render::Frame frame() const;
  render::Style style() const;
  Timeline timeline() const;
  /// Median interval between the pose samples of the first segment, seconds.
  double SampleInterval() const;
};

/// The run a scene's source names (`poses:`, `points.source`, `compare.run`, `panel.source`),
/// read with its format, map, occupant and units; `model` for an OpenSim model's coordinates. An
/// error that names no file (a format the scene got wrong) is the scene's, at the source's line.
crashreel::Run ReadRunSource(const RunSourceSpec& source, const std::filesystem::path& scene_file,
                             const std::optional<std::filesystem::path>& model = std::nullopt);

/// Throws the scene's error for a `key` (traces.segment, belts.path.segment, camera.follow)
/// naming a segment the run has no poses of, with the nearest names; returns when it has them.
void RequireSegment(const PoseTrack& poses, const std::string& segment, const std::string& key,
                    const std::filesystem::path& file, int line);

/// Loads a scene and everything it refers to. Throws crashreel::Error naming the file and line.
LoadedScene LoadSceneFiles(const std::filesystem::path& scene_path);
/// The same for a scene already read (or made, e.g. SceneOfModel for an OpenSim model).
LoadedScene LoadSceneFiles(SceneSpec spec);

}  // namespace crashreel::pipeline
