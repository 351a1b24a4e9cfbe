#pragma once
/// @file
/// Everything one render needs that is derived once from a loaded scene (after the command
/// line's overrides): the model with the second seat row and the grid added, the camera path
/// fitted once, the style, the overlay settings.

#include <memory>
#include <string>
#include <vector>

#include "pipeline/scene_setup.hpp"
#include "render/camera_path.hpp"
#include "render/overlay.hpp"
#include "render/plot.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"

namespace crashreel::pipeline {

struct RenderSetup {
  render::Model model;
  std::vector<Mesh> meshes;
  render::Frame frame = render::Frame::kSled;
  render::Style style;
  std::vector<render::CameraPath> camera;  ///< exactly one; a vector for late construction
  render::FollowPath follow;               ///< `camera.follow`: added to the camera; empty: none
  Eigen::AlignedBox3d bounds;              ///< what the animation covers in `frame`
  double grid_spacing = 0;                 ///< metres, 0 without a grid
  OverlaySpec overlay;
  /// Which run is which when a second one is compared ("solid: A   ghost: B"); empty: none.
  std::string legend;
  OutputSpec output;
  /// `force_scale:` when the scene draws forces: the legend's arrow is a round multiple of its
  /// force (1, 2, 5 x 10^k times it) at least 1/16 of the view's height long.
  std::optional<ForceScaleSpec> force_key;
  std::string length_unit = "m";  ///< the scene's units, for the dents' depths in the overlay
  double metres_per_unit = 1;
  /// The plot panel (`panel:`): its plots (cursor set per frame) and where the 3-D view and
  /// the panel lie in the output frame; no plots, no panel: the view is the whole frame.
  std::vector<render::Plot> panel;
  render::PlotArea view_area, panel_area;

  /// Multi-view (`tiles:`): each tile's place in the view area, camera, style and label; empty:
  /// one view, `camera` and `style`.
  struct Tile {
    render::PlotArea area;
    std::vector<render::CameraPath> camera;  ///< exactly one
    render::Style style;
    std::string label;
    /// What the tile draws when not the setup's model (`compare: { style: tiles }`: one run
    /// each); empty: `model`.
    std::shared_ptr<const render::Model> model;
  };
  std::vector<Tile> tiles;

  render::DrawList At(double t) const;
  /// Tile i's draw list at time t.
  render::DrawList AtTile(std::size_t i, double t) const;
};

/// Draws frames of a prepared scene, overlays included; one GL context for all of them.
class FrameRenderer {
 public:
  explicit FrameRenderer(const RenderSetup& setup);
  ~FrameRenderer();
  /// The picture at time t; `frame` is the movie frame number shown when the overlay asks.
  void Draw(double t, std::int64_t frame, Image* out);
  std::string Description() const { return renderer_->Description(); }

 private:
  void DrawForceKey(double t, Image* out);
  render::PlotStyle PanelStyle() const;  ///< the panel's fonts and lines at the frame's height
  const RenderSetup& setup_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<render::TextOverlay> text_;
  std::unique_ptr<render::TextOverlay> tile_text_;  ///< the tiles' labels, sized for a tile
  Image view_;  ///< the 3-D view (or a tile) when a panel or other tiles share the frame
  std::vector<render::Plot> plots_;
  std::vector<render::PlotArea> plot_areas_;
  Mesh deformed_;  ///< a deformable mesh at the frame's time, before it is uploaded
  std::vector<std::string> dents_;  ///< this frame's dent depths, for the overlay
};

/// The force the legend of arrows shows: the smallest 1, 2, 5 x 10^k multiple of the scale's
/// force (in its unit) whose arrow is at least 1/16 of `view_height` pixels long.
double ForceKeyForce(const ForceScaleSpec& key, double pixels_per_metre, double view_height);
/// Image pixels per metre for a view `view_height` pixels high: at the target for perspective.
double PixelsPerMetre(const render::Camera& camera, double view_height);

/// The grid spacing for a scene unit and the extent to cover: a round number of scene units
/// giving at most about 24 lines across `extent` (metres).
double GridSpacing(const std::string& unit, double metres_per_unit, double extent);

/// A grid of lines (a lines-only mesh) in the horizontal plane z = `z` covering `box`'s
/// footprint, lines on multiples of `spacing`.
Mesh FloorGrid(const Eigen::AlignedBox3d& box, double z, double spacing);

/// A vertical grid in the plane through `origin` spanned by the horizontal unit vector `across`
/// and the vertical, covering `box`.
Mesh BackdropGrid(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& across, double spacing);

/// Throws crashreel::Error naming the scene file and line for a camera the keys cannot make.
RenderSetup PrepareRender(const LoadedScene& scene);
/// The same, taking the scene's drawn points (model.points) instead of copying them (a binout's
/// nodes are hundreds of MB); the rest of `scene` is left as it was.
RenderSetup PrepareRender(LoadedScene&& scene);

}  // namespace crashreel::pipeline
