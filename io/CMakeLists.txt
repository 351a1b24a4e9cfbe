# Sources are globbed so that each reader/writer is one .cpp beside its header.
file(GLOB crashreel_io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
list(FILTER crashreel_io_sources EXCLUDE REGEX "/video_libav\\.cpp$")
add_library(crashreel_io ${crashreel_io_sources})
target_link_libraries(crashreel_io
  PUBLIC crashreel_kinematics crashreel_dynamics
  PRIVATE crashreel_warnings yaml-cpp assimp::assimp PNG::PNG PkgConfig::MINIZIP
          Threads::Threads PkgConfig::TINYXML2 ZLIB::ZLIB ${CMAKE_DL_LIBS})

# The movie module (io/internal/video_module.hpp): H.264 and video decoding through libav, in a
# shared module beside the programs that io/video.cpp opens when a movie is written or read, so
# that a still, a simulation or `info` does not load libav's ~120 codec libraries at start-up.
# It carries its own copy of the error type's code (crashreel::Error is caught by name across
# the boundary, as the C++ ABI does for types without a key function).
crashreel_module(crashreel_video OUTPUT crashreel-video USER crashreel_io SOURCES video_libav.cpp
                 internal/yuv420.cpp)
target_link_libraries(crashreel_video PRIVATE crashreel_warnings Eigen3::Eigen PkgConfig::LIBAV
                      Threads::Threads)
