cmake_minimum_required(VERSION 3.25)
# C is needed too: PCL's VTK config looks for MPI C.
project(radar4d VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No -march=native: outputs must not depend on the build machine's vector width.

option(RADAR4D_BUILD_TESTS "Build the test suite" ON)
option(RADAR4D_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(RADAR4D_SLOW_TESTS "Also register the slow tests (label slow), which the default run leaves out" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)

# RADAR4D_SANITIZE: everything built with AddressSanitizer and UndefinedBehaviorSanitizer (any
# undefined behaviour aborts), for the sanitized test run of .ci/run. With clang the code is also
# instrumented for libFuzzer's coverage and the fuzz targets of tests/fuzz/ are built
# (scripts/sanitized_checks.sh configures this build).
option(RADAR4D_SANITIZE "Build with -fsanitize=address,undefined (clang: and the libFuzzer targets)" OFF)
if(RADAR4D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # -O1 after the build type's -O3 (the last -O wins), as AddressSanitizer's documentation
  # suggests, for CI time. Measured on 2026-12-21: 8 random sources compiled in 64.7 s against
  # 70.9 s (LibTorch's gain nothing: their time is parsing), the whole sanitized build took
  # 1068 s against 1413 s earlier that day, and its tests about as long (2125 s of test time
  # against 2174 s; the simulator's up to 45 % slower, LibTorch's faster).
  add_compile_options(-O1)
  # A unity build (CMake merges each target's sources into batches of 8): under the sanitizers a
  # unit's time is mostly code generation for the templates it instantiates (fmt, nlohmann::json,
  # CLI11, TBB), which a batch instantiates once. Measured on 2026-12-25: the sanitized build took
  # 424 s against 508 s, the radar4d program's sources 113 s of compiler time against 256 s one
  # by one (424 s includes lld's links, below). The main build keeps compiling each source on its
  # own (except the radar4d program's: app/CMakeLists.txt), so a source that needs an include it
  # lacks still fails there.
  set(CMAKE_UNITY_BUILD ON)
endif()
# lld where it is installed (scripts/setup.sh installs it): on 2026-12-25 the sanitized build's
# programs and the networks module linked in 9 s against 32 s with GNU ld, the main build's in 8 s
# against 19 s.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld RADAR4D_HAVE_LLD)
if(RADAR4D_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# GCC 12 reports false -Wrestrict overlaps in std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# The repository root is the only include root: #include "sim/radar/radar_model.hpp".
set(RADAR4D_ROOT ${CMAKE_CURRENT_SOURCE_DIR})


# RADAR4D_INFER_ONLY: infer/'s networks with training, evaluation and inference, and a radar4d
# with only models, train, eval and infer, from LibTorch and header-only libraries alone (no
# Embree, assimp, OpenCV, PCL, yaml-cpp, TBB or OSMesa): for a GPU machine that has nothing else.
option(RADAR4D_INFER_ONLY "Build only infer/ and radar4d models/train/eval/infer (LibTorch and header-only libraries)" OFF)

find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(xtensor REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(RADAR4D_INFER_ONLY)
  # spdlog and fmt as headers: no libspdlog.so or libfmt.so to install beside the binary.
  find_package(fmt REQUIRED)
  find_path(RADAR4D_SPDLOG_INCLUDE_DIR spdlog/spdlog.h REQUIRED)
  add_library(radar4d_logging INTERFACE)
  target_include_directories(radar4d_logging SYSTEM INTERFACE ${RADAR4D_SPDLOG_INCLUDE_DIR})
  target_compile_definitions(radar4d_logging INTERFACE SPDLOG_FMT_EXTERNAL)
  target_link_libraries(radar4d_logging INTERFACE fmt::fmt-header-only Threads::Threads)

  add_subdirectory(core)
  add_subdirectory(infer)
  add_subdirectory(app)
  include(cmake/install.cmake)
  # The tests and benchmarks need the simulator; the full build runs them.
  return()
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(radar4d_logging INTERFACE)
target_link_libraries(radar4d_logging INTERFACE spdlog::spdlog)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(infer)
add_subdirectory(render)
add_subdirectory(render/golden)
add_subdirectory(app)
add_subdirectory(assets/tools)
# cmake --install: the binary, the networks module, scenes and assets, and find_package(radar4d).
include(cmake/install.cmake)

if(RADAR4D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RADAR4D_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # libFuzzer's coverage instrumentation (a callback at every comparison) only in the readers the
  # fuzz targets drive: everywhere it made the sanitized test suite several times slower. The
  # sanitizer runtime gives the test programs no-op callbacks; only the fuzz targets link
  # libFuzzer itself. The two torch sources leave LibTorch's precompiled header (built without
  # the coverage flags) and include ATen/core/ivalue.h first, as that header does (infer/).
  file(GLOB RADAR4D_FUZZED_SIM_SOURCES ${RADAR4D_ROOT}/sim/scene/*.cpp)
  file(GLOB RADAR4D_FUZZED_INFER_SOURCES ${RADAR4D_ROOT}/infer/io/*.cpp)
  list(APPEND RADAR4D_FUZZED_INFER_SOURCES ${RADAR4D_ROOT}/infer/dataset/npy.cpp)
  set_source_files_properties(${RADAR4D_FUZZED_SIM_SOURCES} DIRECTORY sim PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  set_source_files_properties(${RADAR4D_FUZZED_INFER_SOURCES} DIRECTORY infer PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  set_source_files_properties(${RADAR4D_ROOT}/infer/model/torch_save_reader.cpp ${RADAR4D_ROOT}/infer/model/checkpoint.cpp
    DIRECTORY infer PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS "-fsanitize=fuzzer-no-link;-include;ATen/core/ivalue.h")
  add_subdirectory(tests/fuzz)
endif()
if(RADAR4D_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
