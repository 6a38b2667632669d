# Golden-image regression cases: every folder here with a case.yaml is one ctest test running
# `radar4d golden check` on that case alone. The folders are globbed when CMake configures
# (CONFIGURE_DEPENDS: a new case folder reconfigures on the next build). Failure artifacts go
# to <build>/golden-artifacts/<case>/. Regenerate with `radar4d golden update tests/golden`.
file(GLOB RADAR4D_GOLDEN_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/case.yaml)
foreach(case_file ${RADAR4D_GOLDEN_CASE_FILES})
  get_filename_component(case_dir ${case_file} DIRECTORY)
  get_filename_component(case_name ${case_dir} NAME)
  add_test(NAME golden.${case_name}
    COMMAND radar4d golden check ${CMAKE_CURRENT_SOURCE_DIR} --case ${case_name}
            --artifacts ${CMAKE_BINARY_DIR}/golden-artifacts)
  set_tests_properties(golden.${case_name} PROPERTIES TIMEOUT 300 LABELS golden)
endforeach()
