# The command line: a thin main over a tested library.
file(GLOB crashreel_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/crashreel/*.cpp)
list(FILTER crashreel_cli_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(crashreel_cli ${crashreel_cli_sources})
target_compile_definitions(crashreel_cli PRIVATE
  CRASHREEL_VERSION="${PROJECT_VERSION}" CRASHREEL_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(crashreel_cli PUBLIC crashreel_pipeline crashreel_io crashreel_render crashreel_injury crashreel_dynamics
                      PRIVATE crashreel_warnings Threads::Threads)

# The program, started by `crashreel` (crashreel/launcher/main.cpp), which sets glibc's malloc
# tunables for it first.
add_executable(crashreel-main crashreel/main.cpp)
target_link_libraries(crashreel-main PRIVATE crashreel_cli crashreel_warnings)
add_executable(crashreel crashreel/launcher/main.cpp)
target_link_libraries(crashreel PRIVATE crashreel_warnings)
add_dependencies(crashreel crashreel-main)

add_executable(crashreel-bench bench/bench.cpp)
target_link_libraries(crashreel-bench PRIVATE crashreel_cli crashreel_assetgen crashreel_warnings)

# Generator of the default assets (assets/): `build/crashreel-assetgen assets`.
add_library(crashreel_assetgen assetgen/primitives.cpp assetgen/writers.cpp assetgen/assets.cpp
            assetgen/opensim.cpp)
# io for the OpenSim example's .vtp meshes (io/vtp's writer).
target_link_libraries(crashreel_assetgen PUBLIC crashreel_kinematics
                      PRIVATE crashreel_io crashreel_warnings)
add_executable(crashreel-assetgen assetgen/main.cpp)
target_link_libraries(crashreel-assetgen PRIVATE crashreel_assetgen crashreel_warnings)

# HIC36 timing against the exhaustive search: `build/crashreel-injury-bench`.
add_executable(crashreel-injury-bench bench/injury_bench.cpp)
target_link_libraries(crashreel-injury-bench PRIVATE crashreel_injury crashreel_warnings)

# Wall time of the 200 ms FAR 25.562 Test 2 simulation: `build/crashreel-sim-bench`.
add_executable(crashreel-sim-bench bench/sim_bench.cpp)
target_link_libraries(crashreel-sim-bench PRIVATE crashreel_dynamics crashreel_warnings)

# Loading a 100-channel, 100k-sample ISO-MME test against reading its bytes:
# `build/crashreel-import-bench`.
add_executable(crashreel-import-bench bench/import_bench.cpp)
target_link_libraries(crashreel-import-bench PRIVATE crashreel_io crashreel_warnings)

# Loading a 10-minute 200-marker C3D against reading its bytes: `build/crashreel-c3d-bench`.
add_executable(crashreel-c3d-bench bench/c3d_bench.cpp)
target_link_libraries(crashreel-c3d-bench PRIVATE crashreel_io crashreel_warnings)

# Reading a 100 MB binout and rendering its first still: `build/crashreel-lsdyna-bench`
# (also writes the LS-DYNA fuzz seeds and the README's example binout).
add_executable(crashreel-lsdyna-bench bench/lsdyna_bench.cpp)
target_link_libraries(crashreel-lsdyna-bench PRIVATE crashreel_io crashreel_warnings)

# A 1000-frame OpenSim movie at 720p against the same meshes and poses as a native scene:
# `build/crashreel-opensim-bench` (issue 15).
add_executable(crashreel-opensim-bench bench/opensim_bench.cpp)
target_link_libraries(crashreel-opensim-bench PRIVATE crashreel_pipeline crashreel_io crashreel_warnings)
