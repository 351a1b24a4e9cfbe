#pragma once
// The interface between render/renderer.cpp and the GL module (render/internal/osmesa_renderer.cpp,
// built as the shared module crashreel-gl.so beside the programs). Only the module links
// libOSMesa, and with it LLVM (for llvmpipe): loading and relocating those takes about 60 ms,
// which a program that draws nothing (`info`, `simulate`, `hic`, ...) no longer pays at
// start-up, and which `render`, `still` and `demo` spend on a thread while the scene loads
// (render::PreloadGlModule). Built from this source tree in the same build: no versioning beyond
// a check of kGlModuleVersion.

#include <cstddef>
#include <string>

#include "render/renderer.hpp"

namespace crashreel::render::internal {

inline constexpr int kGlModuleVersion = 1;

/// Renderer's operations on the module's own renderer object (opaque here).
struct GlModuleApi {
  int version = 0;  ///< kGlModuleVersion of the module's build
  void* (*create)(const RendererOptions& options) = nullptr;  ///< throws crashreel::Error
  void (*destroy)(void* renderer) = nullptr;
  std::size_t (*add_mesh)(void* renderer, const Mesh& mesh) = nullptr;
  void (*update_mesh)(void* renderer, std::size_t index, const Mesh& mesh) = nullptr;
  void (*draw)(void* renderer, const DrawList& list, Image* out) = nullptr;
  std::string (*description)(void* renderer) = nullptr;
};

}  // namespace crashreel::render::internal

/// The module's one exported symbol.
extern "C" const crashreel::render::internal::GlModuleApi* crashreel_gl_module();
inline constexpr const char* kCrashreelGlModuleSymbol = "crashreel_gl_module";
