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
  metrics/segmentation_metrics.cpp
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

# TMVA4D networks. The variant table and the loader of the network module need no torch
# (radar4d_networks_api, what the CLI links); the networks (radar4d_model, LibTorch) go into
# libradar4d_networks.so beside the binary, loaded only by commands that need a network, since
# LibTorch spends about 1.2 s initialising when a program starts (infer/model/network_module.hpp).
add_library(radar4d_networks_api
  model/variants.cpp
  model/network_module.cpp
)
set_target_properties(radar4d_networks_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(radar4d_networks_api PUBLIC radar4d_core PRIVATE ${CMAKE_DL_LIBS})

add_library(radar4d_model model/tmva4d.cpp model/losses.cpp)
set_target_properties(radar4d_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(radar4d_model PUBLIC radar4d_networks_api ${TORCH_LIBRARIES})

add_library(radar4d_networks MODULE model/network_module_impl.cpp)
target_link_libraries(radar4d_networks PRIVATE radar4d_model)
set_target_properties(radar4d_networks PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                                                  CXX_VISIBILITY_PRESET hidden)
