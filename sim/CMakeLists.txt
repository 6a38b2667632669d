# The simulator: scenes, motion, meshes (assimp), ray casting (Embree), the radar model.
add_library(radar4d_sim
  scene/materials.cpp
  scene/material_colors.cpp
  scene/scene.cpp
  scene/yaml_reader.cpp
  scene/scene_loader.cpp
  scene/sweep_file.cpp
  scene/scene_writer.cpp
  motion/trajectory.cpp
  radar/radar_params.cpp
  radar/ray_grid.cpp
  radar/radar_model.cpp
  radar/particle_radar.cpp
  geometry/mesh_loader.cpp
  geometry/ray_caster.cpp
  people/skinning.cpp
  world/world.cpp
  camera/label_camera.cpp
  camera/lwir_band.cpp
  camera/camera_images.cpp
  simulator.cpp
)
target_link_libraries(radar4d_sim
  PUBLIC radar4d_core yaml-cpp TBB::tbb
  PRIVATE embree assimp::assimp)
target_compile_definitions(radar4d_sim PRIVATE RADAR4D_SOURCE_ASSETS_DIR="${RADAR4D_ROOT}/assets")
