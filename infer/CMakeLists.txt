# Recorded and simulated data on disk (radar PCD, label and camera PNGs today; heatmaps, Dataset4d and
# TMVA4D later).
# Must not depend on sim/: recorded data uses it without a simulator.
add_library(radar4d_infer
  io/radar_pcd.cpp
  io/png_codec.cpp
  io/label_png.cpp
  io/image_png.cpp
)
target_include_directories(radar4d_infer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(radar4d_infer PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(radar4d_infer PUBLIC radar4d_core PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgcodecs)
