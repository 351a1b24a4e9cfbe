#pragma once
/// @file
/// The movie of a loaded scene (tools/crashreel/cli.cpp), for the commands that render one.

#include <ostream>
#include <string>

#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"

namespace crashreel::cli {

/// Renders `timeline` of the scene to `output` (MP4 or an image sequence); `shown` is the name
/// printed (a staging folder's file is shown under its final name). Interrupts leave nothing.
/// `drawers` threads draw (each its own GL context and overlays), frame k by drawer
/// k mod drawers; the movie is the same whatever their number.
void RenderMovie(const pipeline::LoadedScene& scene, const pipeline::RenderSetup& setup,
                 const pipeline::Timeline& timeline, const std::string& output,
                 const std::string& shown, std::ostream& out, bool progress, int drawers);

}  // namespace crashreel::cli
