# Tests mirror the module tree: tests/<module>/<area>/test_*.cpp. Each test program links the
# module it tests; the CLI tests run the built radar4d binary.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RADAR4D_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# radar4d_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(radar4d_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${RADAR4D_ROOT})
  target_compile_definitions(${name} PRIVATE
    RADAR4D_TEST_DATA_DIR="${RADAR4D_TEST_DATA}"
    RADAR4D_BINARY="$<TARGET_FILE:radar4d>"
    RADAR4D_SOURCE_DIR="${RADAR4D_ROOT}"
    RADAR4D_PYTHON="/usr/bin/python3")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(infer)
add_subdirectory(app)
