# Tests mirror the module tree: tests/<module>/<area>/test_*.cpp. Each test program links the
# module it tests; the CLI tests run the built radar4d binary.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RADAR4D_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# radar4d_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [COST <seconds>]
#                  [SHARED_FIXTURE])
# LABELS lets a long suite be left out with `ctest -LE <label>`. COST, the rough seconds of the
# program's longest test, makes `ctest -j` start it first on a fresh build tree (CTest only learns
# the times after a run), so that a long test does not start last and run alone at the end.
# SHARED_FIXTURE: the program's SharedFixture.* cases make, once per ctest run, what its other
# cases share (each case is a process of its own), into the folder RADAR4D_SHARED_FIXTURE_DIR
# names; they are a CTest fixture that the other cases require, registered here rather than
# discovered.
function(radar4d_add_test name)
  cmake_parse_arguments(ARG "SHARED_FIXTURE" "COST" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${RADAR4D_ROOT})
  if("radar4d_model" IN_LIST ARG_LIBS)
    # LibTorch's header precompiled for radar4d_model; GCC takes it only with the same -fPIC (and
    # the same -O, so these keep the build type's).
    target_precompile_headers(${name} REUSE_FROM radar4d_model)
    target_compile_options(${name} PRIVATE -fPIC)
  else()
    # The code under test is in the libraries and the radar4d binary, built with the build
    # type's flags; the test programs themselves (GoogleTest's macros, fixtures, checks) compile
    # 20-30 % faster at -O1 than at -O3.
    target_compile_options(${name} PRIVATE -O1)
  endif()
  if(RADAR4D_SANITIZE)
    # A test may do less of what only the main build's figures need (test_train_eval_infer.cpp).
    target_compile_definitions(${name} PRIVATE RADAR4D_SANITIZED_TESTS)
  endif()
  target_compile_definitions(${name} PRIVATE
    RADAR4D_TEST_DATA_DIR="${RADAR4D_TEST_DATA}"
    RADAR4D_BINARY="$<TARGET_FILE:radar4d>"
    RADAR4D_SOURCE_DIR="${RADAR4D_ROOT}"
    RADAR4D_PYTHON="/usr/bin/python3")
  set(properties TIMEOUT 600)
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  if(ARG_COST)
    list(APPEND properties COST ${ARG_COST})
  endif()
  set(discovery_filter)
  set(program_filter)
  if(ARG_SHARED_FIXTURE)
    set(fixture_environment RADAR4D_SHARED_FIXTURE_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}-shared-fixture)
    add_test(NAME ${name}.SharedFixture COMMAND ${name} --gtest_filter=SharedFixture.*)
    set_tests_properties(${name}.SharedFixture PROPERTIES ${properties} FIXTURES_SETUP ${name} ENVIRONMENT ${fixture_environment})
    list(APPEND properties FIXTURES_REQUIRED ${name} ENVIRONMENT ${fixture_environment})
    set(discovery_filter TEST_FILTER -SharedFixture.*)
    set(program_filter --gtest_filter=-SharedFixture.*)
  endif()
  if(RADAR4D_SANITIZE)
    # The sanitized build runs each program's cases in one process, a ctest test per program: a
    # sanitized process takes 1-4 s to start and to check for leaks at exit (LibTorch's and
    # GDAL's static initializers, instrumented allocations), paid per case when every case is a
    # process of its own, and discovery would start each program once more at build time. The
    # main build keeps a ctest test per case.
    add_test(NAME ${name} COMMAND ${name} ${program_filter})
    set_tests_properties(${name} PROPERTIES ${properties} TIMEOUT 1800)  # for all of its cases
  else()
    gtest_discover_tests(${name} ${discovery_filter} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(infer)
add_subdirectory(app)
add_subdirectory(render)
add_subdirectory(render/golden)
add_subdirectory(golden)
# The installed package's consumer links the installed static libraries without the sanitizer
# runtime, so packaging is checked by the main build only.
if(NOT RADAR4D_SANITIZE)
  add_subdirectory(package)
endif()

add_test(NAME architecture COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture.sh ${RADAR4D_ROOT})

# Every header compiles on its own (style.md rule 2): one translation unit per header. A compile
# check only, so the sanitizer build (RADAR4D_SANITIZE) leaves it to the main build.
if(NOT RADAR4D_SANITIZE)
file(GLOB_RECURSE RADAR4D_HEADERS RELATIVE ${RADAR4D_ROOT}
  ${RADAR4D_ROOT}/core/*.hpp ${RADAR4D_ROOT}/sim/*.hpp ${RADAR4D_ROOT}/infer/*.hpp ${RADAR4D_ROOT}/render/*.hpp ${RADAR4D_ROOT}/app/*.hpp)
set(RADAR4D_HEADER_UNITS)
set(RADAR4D_TORCH_HEADER_UNITS)
foreach(header ${RADAR4D_HEADERS})
  string(MAKE_C_IDENTIFIER ${header} unit)
  set(unit_file ${CMAKE_CURRENT_BINARY_DIR}/headers/${unit}.cpp)
  file(CONFIGURE OUTPUT ${unit_file} CONTENT "#include \"${header}\"\n")
  file(READ ${RADAR4D_ROOT}/${header} header_text)
  if(header_text MATCHES "#include (<torch/torch.h>|\"infer/model/tmva4d.hpp\")")
    list(APPEND RADAR4D_TORCH_HEADER_UNITS ${unit_file})
  else()
    list(APPEND RADAR4D_HEADER_UNITS ${unit_file})
  endif()
endforeach()
add_library(radar4d_header_check OBJECT ${RADAR4D_HEADER_UNITS})
# radar4d_model brings torch's include path for the headers that include infer/model/tmva4d.hpp.
target_link_libraries(radar4d_header_check PRIVATE radar4d_sim radar4d_infer radar4d_model radar4d_render CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
# The headers that include torch/torch.h (themselves or through infer/model/tmva4d.hpp) are
# checked with LibTorch's precompiled header, which holds what they include first anyway: parsing
# torch/torch.h took 20 s a header, 103 s of the main build's 1,700 s of compile time. What else they need
# is still checked.
add_library(radar4d_header_check_torch OBJECT ${RADAR4D_TORCH_HEADER_UNITS})
target_link_libraries(radar4d_header_check_torch PRIVATE radar4d_model nlohmann_json::nlohmann_json)
target_include_directories(radar4d_header_check_torch PRIVATE ${RADAR4D_ROOT})
target_precompile_headers(radar4d_header_check_torch REUSE_FROM radar4d_model)
target_compile_options(radar4d_header_check_torch PRIVATE -fPIC)
# Parsed and type-checked only (-fsyntax-only): no object file is needed.
set_target_properties(radar4d_header_check radar4d_header_check_torch PROPERTIES
  CXX_COMPILER_LAUNCHER ${RADAR4D_ROOT}/cmake/syntax_check_launcher.sh)
endif()

# The committed meshes are exactly what the committed generator writes.
add_test(NAME assets_regenerate_identically
  COMMAND sh -c "out=$(mktemp -d) && $<TARGET_FILE:radar4d_make_assets> \"$out\" >/dev/null && diff -r \"$out/people\" '${RADAR4D_ROOT}/assets/people' && diff -r \"$out/primitives\" '${RADAR4D_ROOT}/assets/primitives' && diff -r \"$out/environments\" '${RADAR4D_ROOT}/assets/environments' && diff -r \"$out/props\" '${RADAR4D_ROOT}/assets/props'; status=$?; rm -rf \"$out\"; exit $status")

# Bad inputs (issue 9): malformed scenes, sweeps, meshes, PCDs, images, .npy files, checkpoints
# and calibrations each give exit code 2 and one message naming the file, with no crash, hang or
# partial output (tests/bad-inputs/README.md). /usr/bin/python3 as in RADAR4D_PYTHON above.
add_test(NAME bad_inputs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad-inputs/run_bad_inputs.py $<TARGET_FILE:radar4d> ${RADAR4D_ROOT})
set_tests_properties(bad_inputs PROPERTIES TIMEOUT 300 COST 60)

# Scale-out on Slurm (issue 9): a one-node Slurm cluster started by the test (munged, slurmctld,
# slurmd in a temporary folder, stopped by pid) runs a 4-shard generate through
# scripts/slurm/submit_generate.sh and a two-point stress sweep through submit_stress.sh; the
# merged dataset and the report must equal a single process's. Missing
# Slurm binaries fail it: scripts/setup.sh installs slurm-wlm and munge.
# The main build runs it: what it adds to the sanitized run is the scripts and the cluster, while
# the commands it submits (generate --shard, --merge, stress --point, --report) are sanitized by
# the Generate and RunCommand tests.
if(NOT RADAR4D_SANITIZE)
  add_test(NAME slurm_generate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_generate.sh ${CMAKE_BINARY_DIR} ${RADAR4D_ROOT})
  set_tests_properties(slurm_generate PROPERTIES TIMEOUT 300 COST 45)
endif()
