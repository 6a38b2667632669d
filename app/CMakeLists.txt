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
    data_paths.cpp
    scenario_run.cpp
    live_run.cpp
    run_command.cpp
    stress_command.cpp
  )
  # The source tree is the last place the built-in scene and the shipped model are looked for.
  set_source_files_properties(data_paths.cpp PROPERTIES COMPILE_DEFINITIONS RADAR4D_SOURCE_ROOT="${RADAR4D_ROOT}")
  target_link_libraries(radar4d PRIVATE radar4d_sim radar4d_infer radar4d_render radar4d_golden radar4d_networks_api CLI11::CLI11 radar4d_logging nlohmann_json::nlohmann_json TBB::tbb)
endif()
# The binary sits at the top of the build tree, where the README and the tests call it.
set_target_properties(radar4d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# models, train, eval and infer load the networks module at run time.
add_dependencies(radar4d radar4d_networks)
