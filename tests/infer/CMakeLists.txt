# radar.pcd as a file format, read back through PCL itself and an independent Python reader.
radar4d_add_test(test_radar_pcd SOURCES test_radar_pcd.cpp LIBS radar4d_infer ${PCL_LIBRARIES})
target_include_directories(test_radar_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_radar_pcd PRIVATE ${PCL_DEFINITIONS})
# Part of it runs `radar4d simulate`.
add_dependencies(test_radar_pcd radar4d)
# labels.png as a file format, read back by our reader and an independent Python one.
radar4d_add_test(test_label_png SOURCES test_label_png.cpp LIBS radar4d_infer opencv_core opencv_imgcodecs)
# camera.png and thermal.png as file formats.
radar4d_add_test(test_image_png SOURCES test_image_png.cpp LIBS radar4d_infer opencv_core opencv_imgcodecs)
# The library-free PNG encoder of the infer-only build, decoded by OpenCV (libpng).
radar4d_add_test(test_png_stored SOURCES test_png_stored.cpp LIBS radar4d_infer_data opencv_core opencv_imgcodecs)
add_subdirectory(heatmap)
add_subdirectory(dataset)
add_subdirectory(model)
add_subdirectory(metrics)
add_subdirectory(training)
# Recorded PCD layouts (own, Sensrad, pre-projected): round trips, layout recognition, RCS
# derivation, and every malformed file as an InputError (radar.pcd's validation included).
radar4d_add_test(test_recorded_pcd SOURCES test_recorded_pcd.cpp LIBS radar4d_infer GTest::gmock)
# The radar→thermal calibration file: exact round trip and every bad file.
radar4d_add_test(test_calibration_file SOURCES test_calibration_file.cpp LIBS radar4d_infer GTest::gmock)
