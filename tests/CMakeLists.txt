# One executable per module; files follow the source tree (tests/io/pose_csv_test.cpp tests
# io/pose_csv.cpp). GL tests end in _gl_test.cpp and carry the ctest label `gl`.
set(CRASHREEL_TEST_OUTPUT_DIR ${CMAKE_BINARY_DIR}/test-output)
file(MAKE_DIRECTORY ${CRASHREEL_TEST_OUTPUT_DIR})

function(crashreel_test_suite name)
  cmake_parse_arguments(ARG "IMAGES" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
  if(ARG_IMAGES)
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/image_support.cpp)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest GTest::gtest_main
                        crashreel_warnings)
  # Build time (CI's two cores build the suite twice): the test drivers share one precompiled
  # header of GoogleTest, Eigen and the standard library, and are compiled at -O1 (what they
  # test, the libraries, keeps the build type's -O3). In the sanitizer build the drivers get
  # AddressSanitizer only: UBSan instrumentation of GoogleTest's assertion code doubled their
  # compile time, and the product code they call is in the libraries, which keep both sanitizers.
  target_precompile_headers(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/precompiled.hpp)
  # Through the precompiled header GCC 12 reports -Warray-bounds and -Wstringop-overflow inside
  # libstdc++'s inlined std::string code (operator+ in three drivers that compile clean without
  # it); these two stay on for the libraries and tools.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
  if(CRASHREEL_SANITIZE AND NOT CRASHREEL_FUZZ)
    target_compile_options(${name} PRIVATE -fno-sanitize=undefined)
  endif()
  target_compile_definitions(${name} PRIVATE
    CRASHREEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CRASHREEL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    CRASHREEL_TEST_OUTPUT_DIR="${CRASHREEL_TEST_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(ARG_LABEL)
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

file(GLOB kinematics_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/kinematics/*_test.cpp)
crashreel_test_suite(kinematics_tests SOURCES ${kinematics_tests} LIBS crashreel_kinematics)

file(GLOB injury_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/injury/*_test.cpp)
crashreel_test_suite(injury_tests SOURCES ${injury_tests} LIBS crashreel_injury)

file(GLOB io_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cpp)
list(FILTER io_tests EXCLUDE REGEX "_samples_test\\.cpp$")
# The YAML writer is checked by reading back with yaml-cpp, the readers' library; the ISO-MME zip
# test writes its archive with minizip.
crashreel_test_suite(io_tests SOURCES ${io_tests} LIBS crashreel_io PkgConfig::LIBAV yaml-cpp
                     PkgConfig::MINIZIP)

# Readers checked against the real files of other tools in ../shared/samples (label `samples`;
# each case skips with a message when ../shared is absent).
file(GLOB io_samples_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*_samples_test.cpp)
crashreel_test_suite(io_samples_tests LABEL samples SOURCES ${io_samples_tests} LIBS crashreel_io)

file(GLOB render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp)
list(FILTER render_tests EXCLUDE REGEX "_gl_test\\.cpp$")
# Golden images are read and written as PNG through io (tests may link both peers).
# Plots' SVG is checked by parsing it with expat.
find_package(EXPAT REQUIRED)
crashreel_test_suite(render_tests IMAGES SOURCES ${render_tests}
                     LIBS crashreel_render crashreel_io EXPAT::EXPAT)

# GL tests read golden images and geometry through io, so they link both peers.
file(GLOB render_gl_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_gl_test.cpp)
crashreel_test_suite(render_gl_tests IMAGES LABEL gl SOURCES ${render_gl_tests}
                     LIBS crashreel_render crashreel_io)

file(GLOB tools_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*_test.cpp)
crashreel_test_suite(tools_tests IMAGES LABEL gl SOURCES ${tools_tests}
                     LIBS crashreel_cli crashreel_assetgen PkgConfig::LIBAV)

# Real files of other tools in ../shared/samples (beside the clone); they skip when it is absent.
file(GLOB samples_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/samples/*_test.cpp)
crashreel_test_suite(samples_tests LABEL samples SOURCES ${samples_tests} LIBS crashreel_io)

file(GLOB dynamics_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/dynamics/*_test.cpp)
crashreel_test_suite(dynamics_tests SOURCES ${dynamics_tests}
                     LIBS crashreel_dynamics crashreel_assetgen crashreel_io)

# The fuzz targets' seeds and every input the fuzzers found (tests/fuzz/regressions/NAME/).
crashreel_test_suite(fuzz_replay_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_test.cpp
                     ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/targets.cpp LIBS crashreel_io)
# The interrupt tests signal the real program.
add_dependencies(tools_tests crashreel)

# DESIGN.md's module rules against the #include lines of the sources.
crashreel_test_suite(module_rules_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/module_rules_test.cpp
                     LIBS crashreel_kinematics)

# The validation suite (label `validation`): the published cases V1-V3 from the configs in
# assets/runs/validation/, each figure against its target range (README: Validation).
file(GLOB validation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*_test.cpp)
crashreel_test_suite(validation_tests LABEL validation SOURCES ${validation_tests}
                     LIBS crashreel_io crashreel_dynamics crashreel_injury)

# `crashreel study --slurm` on a private single-node Slurm cluster on localhost (label `slurm`):
# skipped, with its reason, unless run as root with Debian's Slurm and munge installed
# (tools/bootstrap --packages slurm; .ci/run installs them).
add_test(NAME StudySlurm.PrivateClusterMatchesLocalRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/private_cluster_test.sh $<TARGET_FILE:crashreel>)
set_tests_properties(StudySlurm.PrivateClusterMatchesLocalRun PROPERTIES
                     LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)
