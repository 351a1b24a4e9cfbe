# GL-free scene building (camera, draw lists) and CPU text overlays in render/*.cpp; the font in
# render/internal/. The OSMesa back end (render/internal/osmesa_renderer.cpp) is the GL module
# below; render/renderer.cpp opens it. Only the back end sees GL.
file(GLOB crashreel_render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
list(FILTER crashreel_render_sources EXCLUDE REGEX "/osmesa_renderer\\.cpp$")
add_library(crashreel_render ${crashreel_render_sources})
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # plots: lines, text, PNG/SVG/PDF
target_link_libraries(crashreel_render
  PUBLIC crashreel_kinematics
  PRIVATE crashreel_warnings PkgConfig::FREETYPE PkgConfig::FONTCONFIG PkgConfig::CAIRO
          Threads::Threads)

# The GL module (render/internal/gl_module.hpp): the OSMesa back end in a shared module beside
# the programs, opened by render/renderer.cpp, so that libOSMesa and LLVM (about 60 ms of loading
# and relocation) are loaded only by commands that draw, and by those on a thread while their
# scene loads. It carries its own copies of the GL-free code it calls (shading, edge smoothing,
# the camera's matrices, arrows) and of the error type's code (caught by name across the boundary, as
# for the movie module).
crashreel_module(crashreel_gl OUTPUT crashreel-gl USER crashreel_render
                 SOURCES internal/osmesa_renderer.cpp shading.cpp edge_aa.cpp camera.cpp
                         arrow_lines.cpp ${PROJECT_SOURCE_DIR}/sim/kinematics/units.cpp)
# GL_GLEXT_PROTOTYPES: libOSMesa exports the GL entry points itself; link it alone (not libGL).
target_compile_definitions(crashreel_gl PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(crashreel_gl PRIVATE crashreel_warnings Eigen3::Eigen PkgConfig::OSMESA
                      Threads::Threads)
