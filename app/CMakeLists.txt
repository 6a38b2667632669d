# The radar4d command line: a thin layer over sim/, infer/ and render/.
add_executable(radar4d
  main.cpp
  progress.cpp
  frame_json.cpp
  simulate_command.cpp
  simulation_output.cpp
  render_command.cpp
  golden_command.cpp
  dataset_generation.cpp
  generate_command.cpp
  recorded_projection.cpp
  project_command.cpp
  models_command.cpp
  train_command.cpp
  eval_command.cpp
  infer_command.cpp
)
target_link_libraries(radar4d PRIVATE radar4d_sim radar4d_infer radar4d_render radar4d_golden radar4d_networks_api CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json TBB::tbb)
# The binary sits at the top of the build tree, where the README and the tests call it.
set_target_properties(radar4d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# `radar4d models` (and later train/eval/infer) load the networks module at run time.
add_dependencies(radar4d radar4d_networks)
