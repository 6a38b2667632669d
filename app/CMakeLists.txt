# The radar4d command line: a thin layer over sim/, infer/ and render/.
set(RADAR4D_NETWORK_COMMANDS
  main.cpp
  progress.cpp
  run_options.cpp
  models_command.cpp
  train_command.cpp
  eval_command.cpp
  infer_command.cpp
)
if(RADAR4D_INFER_ONLY)
  # models, train, eval and infer on Dataset4d input (recorded sequences are projected by the
  # full build's `radar4d project`).
  add_executable(radar4d ${RADAR4D_NETWORK_COMMANDS})
  target_compile_definitions(radar4d PRIVATE RADAR4D_INFER_ONLY)
  target_link_libraries(radar4d PRIVATE radar4d_infer_data radar4d_networks_api CLI11::CLI11 radar4d_logging nlohmann_json::nlohmann_json)
else()
  # ROS 1 bags (app/rosbag_io.hpp), the one unit that includes ROS. Found by hand: Debian's catkin
  # config for rosbag_storage pulls ROS 2's ament in through pluginlib, and rosbag_storage.pc
  # requires a pluginlib.pc that Debian does not ship. rosbag/bag.h includes pluginlib and
  # class_loader, which include rcutils, rcpputils and ament_index_cpp from folders of their own.
  find_path(RADAR4D_ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
  set(RADAR4D_ROSBAG_INCLUDE_DIRS ${RADAR4D_ROSBAG_INCLUDE_DIR})
  foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp rcutils/allocator.h rcpputils/env.hpp
                 ament_index_cpp/get_package_prefix.hpp)
    string(REGEX REPLACE "/.*" "" package ${header})
    find_path(RADAR4D_${package}_INCLUDE_DIR ${header} PATH_SUFFIXES ${package} REQUIRED)
    list(APPEND RADAR4D_ROSBAG_INCLUDE_DIRS ${RADAR4D_${package}_INCLUDE_DIR})
  endforeach()
  set(RADAR4D_ROSBAG_LIBRARIES)
  foreach(library rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader boost_filesystem)
    find_library(RADAR4D_${library}_LIBRARY ${library} REQUIRED)
    list(APPEND RADAR4D_ROSBAG_LIBRARIES ${RADAR4D_${library}_LIBRARY})
  endforeach()
  add_library(radar4d_rosbag_io STATIC rosbag_io.cpp)
  # C++17: ROS 1's generated message headers use std::allocator<void>::rebind, gone in C++20.
  set_target_properties(radar4d_rosbag_io PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
  target_include_directories(radar4d_rosbag_io PRIVATE ${RADAR4D_ROOT})
  # SYSTEM: boost and the message headers warn under -Wpedantic.
  target_include_directories(radar4d_rosbag_io SYSTEM PRIVATE ${RADAR4D_ROSBAG_INCLUDE_DIRS})
  target_link_libraries(radar4d_rosbag_io PRIVATE ${RADAR4D_ROSBAG_LIBRARIES} radar4d_logging)

  add_executable(radar4d
    ${RADAR4D_NETWORK_COMMANDS}
    frame_json.cpp
    simulate_command.cpp
    simulation_output.cpp
    render_command.cpp
    golden_command.cpp
    dataset_generation.cpp
    generate_command.cpp
    recorded_projection.cpp
    project_command.cpp
    simulation_bag.cpp
    bag_extraction.cpp
    extract_command.cpp
    data_paths.cpp
    scenario_run.cpp
    live_run.cpp
    run_command.cpp
    stress_command.cpp
  )
  # The source tree is the last place the built-in scene and the shipped model are looked for.
  # With a definition of its own, it is compiled without the precompiled header below.
  set_source_files_properties(data_paths.cpp PROPERTIES COMPILE_DEFINITIONS RADAR4D_SOURCE_ROOT="${RADAR4D_ROOT}"
                              SKIP_PRECOMPILE_HEADERS ON)
  target_link_libraries(radar4d PRIVATE radar4d_sim radar4d_infer radar4d_render radar4d_golden radar4d_networks_api CLI11::CLI11 radar4d_logging nlohmann_json::nlohmann_json TBB::tbb
                        radar4d_rosbag_io)
  target_precompile_headers(radar4d PRIVATE <Eigen/Geometry> <opencv2/core.hpp>)
endif()
# The library headers every command includes, parsed once for all of them: CLI11, spdlog and
# nlohmann::json (with Eigen and OpenCV's core, through sim/ and render/, above). Measured on
# run_command.cpp: 14.4 s against 16.7 s (the rest of a unit's time is code generation).
target_precompile_headers(radar4d PRIVATE <CLI/CLI.hpp> <spdlog/spdlog.h> <nlohmann/json.hpp> <filesystem> <string> <vector>)
# The commands are compiled eight sources to a unit in every build (the sanitized build compiles
# the whole project so: CMakeLists.txt). Each source that includes CLI11 generates its option,
# formatter and config classes again (3.4 s of a 5.1 s -O3 compile of a source holding only
# <CLI/CLI.hpp>), and each instantiates fmt and nlohmann::json templates again; measured on
# 2026-12-25 for the main build, this program's 24 sources took 169 s (295 s of compiler time)
# one by one, and 72 s (104 s) as three units. Every header is still compiled on its own by the
# header check (tests/CMakeLists.txt).
set_target_properties(radar4d PROPERTIES UNITY_BUILD ON)
# The binary sits at the top of the build tree, where the README and the tests call it.
set_target_properties(radar4d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# models, train, eval and infer load the networks module at run time.
add_dependencies(radar4d radar4d_networks)
