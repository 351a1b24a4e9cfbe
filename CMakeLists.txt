cmake_minimum_required(VERSION 3.25)
project(crashreel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CRASHREEL_WERROR "Treat compiler warnings as errors" ON)
option(CRASHREEL_TESTS "Build the GoogleTest suites (skipped when GoogleTest is missing)" ON)
option(CRASHREEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CRASHREEL_FUZZ "Build the libFuzzer targets (clang; implies CRASHREEL_SANITIZE)" OFF)

# Sanitizers apply to every target, third-party headers included; any report fails (no recovery).
if(CRASHREEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CRASHREEL_FUZZ needs clang (libFuzzer): use tools/fuzz")
  endif()
  set(CRASHREEL_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(CRASHREEL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every third-party dependency is a Debian 12 package; tools/bootstrap installs them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(assimp 5.2 REQUIRED)  # libassimp-dev 5.2.5 says 5.2.4 in its config
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)  # io: ISO-MME tests as .zip
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)  # io: OpenSim models, VTK PolyData
find_package(ZLIB REQUIRED)  # io: zlib-compressed VTK XML data arrays

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_library(crashreel_warnings INTERFACE)
target_compile_options(crashreel_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion
                       # GCC 12 false positives on std::string at -O3 (GCC bug 105329)
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(CRASHREEL_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC's manual: -fsanitize=address "may produce false positives" of -Wmaybe-uninitialized;
  # GCC 12 reports them inside libstdc++'s <regex> (GCC bug 105562). The Release build keeps it.
  target_compile_options(crashreel_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
if(CRASHREEL_WERROR)
  target_compile_options(crashreel_warnings INTERFACE -Werror)
endif()

# One of crashreel's shared modules (sim/kinematics/module_loader.hpp): built as
# build/OUTPUT.so beside the programs from SOURCES, with every symbol resolved at link time, and
# made known to the library USER that opens it (OUTPUT_MODULE_NAME / _PATH, upper case with
# underscores: crashreel-gl -> CRASHREEL_GL_MODULE_NAME), which depends on it being built.
function(crashreel_module target)
  cmake_parse_arguments(ARG "" "OUTPUT;USER" "SOURCES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/sim/kinematics/error.cpp)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${ARG_OUTPUT}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  string(TOUPPER ${ARG_OUTPUT} macro)
  string(REPLACE "-" "_" macro ${macro})
  target_compile_definitions(${ARG_USER} PRIVATE
    ${macro}_MODULE_NAME="${ARG_OUTPUT}${CMAKE_SHARED_MODULE_SUFFIX}"
    ${macro}_MODULE_PATH="$<TARGET_FILE:${target}>")
  add_dependencies(${ARG_USER} ${target})
  # clang's fuzzing build leaves the sanitizer runtime to the program, so it cannot ask for this.
  if(NOT CRASHREEL_FUZZ)
    target_link_options(${target} PRIVATE -Wl,-z,defs)
  endif()
endfunction()

add_subdirectory(sim/kinematics)
add_subdirectory(sim/injury)
add_subdirectory(sim/dynamics)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(pipeline)
add_subdirectory(tools)

# The demo needs no test framework: without GoogleTest and GoogleMock the tests are skipped.
if(CRASHREEL_TESTS)
  find_package(GTest QUIET)
  if(TARGET GTest::gtest AND TARGET GTest::gmock)
    enable_testing()
    include(GoogleTest)
    add_subdirectory(tests)
  else()
    # NOTICE: one undecorated line on stderr (WARNING would wrap it under a header).
    message(NOTICE "crashreel: tests skipped: GoogleTest/GoogleMock not found "
                   "(install googletest libgtest-dev libgmock-dev, or run tools/bootstrap)")
  endif()
endif()
if(CRASHREEL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
