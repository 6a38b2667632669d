# Regenerates the committed meshes under assets/: build, then run `radar4d_make_assets assets/`.
find_package(nlohmann_json 3 REQUIRED)
add_executable(radar4d_make_assets make_assets.cpp gltf_writer.cpp humanoid.cpp environments.cpp)
target_include_directories(radar4d_make_assets PRIVATE ${RADAR4D_ROOT})
target_link_libraries(radar4d_make_assets PRIVATE nlohmann_json::nlohmann_json)
