#pragma once
/// @file
/// The off-screen back end (MuJoCo's mjr half): OSMesa, OpenGL 4.5 core on llvmpipe. Meshes are
/// uploaded once; each frame only transforms, colours and the camera change.

#include <cstddef>
#include <memory>
#include <string>

#include "render/scene.hpp"
#include "sim/kinematics/mesh.hpp"

namespace crashreel::render {

/// Which parts of Draw run: all of them, or the first few, so that a benchmark can tell where
/// the time goes by difference (crashreel-bench's breakdown). Pictures come from kAll only.
enum class DrawStages {
  kClearAndCopy,  ///< clear the frame and copy it out; nothing drawn
  kGeometry,      ///< + vertex fetch, transform, clipping and culling; nothing rasterised
  kUnlit,         ///< + rasterisation and depth test, surfaces in their flat colour
  kLit,           ///< + lighting (the frame as drawn, before edge smoothing)
  kAll,           ///< + edge smoothing when anti-aliasing is on
};

struct RendererOptions {
  int width = 1280;
  int height = 720;
  /// Anti-aliased edges: lines with their own coverage (GL_LINE_SMOOTH), then the frame's
  /// remaining colour steps (silhouettes, creases) smoothed by EdgeSmoother (edge_aa.hpp).
  bool antialias = true;
  DrawStages stages = DrawStages::kAll;
};

/// Loads the GL module (render/internal/gl_module.hpp: libOSMesa and LLVM, about 60 ms) now,
/// for a command that will draw: call it on a thread of its own while the scene loads. Errors
/// are left for the first Renderer to report.
void PreloadGlModule();

class Renderer {
 public:
  /// Throws crashreel::Error if no off-screen GL context can be made.
  explicit Renderer(const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads a mesh; returns the index DrawItem::mesh refers to (0, 1, 2... in call order).
  std::size_t AddMesh(const Mesh& mesh);
  /// Replaces mesh `index`'s geometry (a deformable part's vertices at this frame's time).
  void UpdateMesh(std::size_t index, const Mesh& mesh);
  /// Draws one frame into `out` (resized to the renderer's size), rows top to bottom.
  void Draw(const DrawList& list, Image* out);
  /// GL_RENDERER and GL_VERSION, for `crashreel info` and bug reports.
  std::string Description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crashreel::render
