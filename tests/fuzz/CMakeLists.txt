# libFuzzer targets (issue 9), built by the clang sanitizer build only (RADAR4D_SANITIZE with
# clang-14, see scripts/sanitized_checks.sh): each reads one input format the way `radar4d` reads
# a user's file, with AddressSanitizer and UndefinedBehaviorSanitizer on. README.md says how to
# run them; ctest runs each for 20 s on its seeds (label fuzz).
function(radar4d_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${RADAR4D_ROOT})
  target_compile_definitions(${name} PRIVATE RADAR4D_SOURCE_DIR="${RADAR4D_ROOT}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if("radar4d_model" IN_LIST ARG_LIBS)
    # As the torch tests: LibTorch's precompiled header, with the same -fPIC.
    target_precompile_headers(${name} REUSE_FROM radar4d_model)
    target_compile_options(${name} PRIVATE -fPIC)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  string(REPLACE "fuzz_" "" format ${name})
  add_test(NAME ${name}_smoke
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh ${CMAKE_BINARY_DIR}/fuzz 20 ${format})
  set_tests_properties(${name}_smoke PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

radar4d_add_fuzz_target(fuzz_scene LIBS radar4d_sim)
radar4d_add_fuzz_target(fuzz_sweep LIBS radar4d_sim)
radar4d_add_fuzz_target(fuzz_pcd LIBS radar4d_infer)
radar4d_add_fuzz_target(fuzz_npy LIBS radar4d_infer_data)
radar4d_add_fuzz_target(fuzz_calibration LIBS radar4d_infer)
radar4d_add_fuzz_target(fuzz_checkpoint LIBS radar4d_model)
