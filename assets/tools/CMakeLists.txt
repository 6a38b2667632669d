# Regenerates the committed meshes under assets/: build, then run `radar4d_make_assets assets/`.
find_package(nlohmann_json 3 REQUIRED)
add_executable(radar4d_make_assets make_assets.cpp gltf_writer.cpp humanoid.cpp environments.cpp)
target_include_directories(radar4d_make_assets PRIVATE ${RADAR4D_ROOT})
target_link_libraries(radar4d_make_assets PRIVATE nlohmann_json::nlohmann_json)
# humanoid.cpp and environments.cpp each have their own kPi and Vec3 (unnamed namespaces), which
# one unity source would merge (the sanitized build is a unity build: CMakeLists.txt).
set_target_properties(radar4d_make_assets PROPERTIES UNITY_BUILD OFF)
