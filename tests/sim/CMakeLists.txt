radar4d_add_test(test_sim_radar
  SOURCES radar/test_analytic_physics.cpp radar/test_radar_model.cpp radar/test_ray_grid.cpp radar/test_particles_radar.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_scene
  SOURCES scene/test_scene_loader.cpp scene/test_sweep_file.cpp motion/test_trajectory.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_geometry
  SOURCES geometry/test_ray_caster.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_people
  SOURCES people/test_skinning.cpp people/test_people_radar.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_camera
  SOURCES camera/test_label_camera.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_camera_images
  SOURCES camera/test_camera_images.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_particle_cameras
  SOURCES camera/test_particle_cameras.cpp
  LIBS radar4d_sim)
radar4d_add_test(test_sim_field_conditions
  SOURCES particles/test_field_conditions.cpp
  LIBS radar4d_sim)
