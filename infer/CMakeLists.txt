# Recorded and simulated data on disk (radar PCD, label and camera PNGs today; heatmaps, Dataset4d and
# TMVA4D later).
# Must not depend on sim/: recorded data uses it without a simulator.
add_library(radar4d_infer
  io/radar_pcd.cpp
  io/pcd_header.cpp
  io/recorded_pcd.cpp
  io/calibration_file.cpp
  io/png_codec.cpp
  io/label_png.cpp
  io/image_png.cpp
  heatmap/heatmaps.cpp
  dataset/npy.cpp
  dataset/dataset4d.cpp
  dataset/recorded_sequences.cpp
)
# The heatmaps are bit-identical to OpenCV and NumPy only without fused multiply-adds.
set_source_files_properties(heatmap/heatmaps.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# heatmaps.cpp's two-thread path (project_heatmaps_into with HeatmapThreads) uses TBB tasks.
target_link_libraries(radar4d_infer PRIVATE TBB::tbb)
target_include_directories(radar4d_infer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(radar4d_infer PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(radar4d_infer PUBLIC radar4d_core nlohmann_json::nlohmann_json PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgcodecs)
# Dataset4d: .npy through xtensor, masks resized with OpenCV.
target_link_libraries(radar4d_infer PRIVATE xtensor opencv_imgproc)
# The calibration file (io/calibration_file.cpp) is strict YAML.
target_link_libraries(radar4d_infer PRIVATE yaml-cpp)
