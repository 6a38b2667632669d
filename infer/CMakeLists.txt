# infer/ must not depend on sim/: recorded data uses it without a simulator.
#
# radar4d_infer_data: the heatmap projection, .npy, the Dataset4d indices and reader, and the
# metrics. No image, point-cloud or YAML library, so training, evaluation and inference also
# build with LibTorch and header-only libraries alone (RADAR4D_INFER_ONLY); TBB, when present,
# gives the projection its two-thread path.
add_library(radar4d_infer_data
  heatmap/heatmaps.cpp
  dataset/npy.cpp
  dataset/dataset4d.cpp
  metrics/segmentation_metrics.cpp
  metrics/resolution_oracle.cpp
  metrics/decision_threshold.cpp
  io/png_stored.cpp
)
# The heatmaps are bit-identical to OpenCV and NumPy only without fused multiply-adds.
set_source_files_properties(heatmap/heatmaps.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(radar4d_infer_data PUBLIC radar4d_core nlohmann_json::nlohmann_json PRIVATE xtensor)
if(TARGET TBB::tbb)
  target_link_libraries(radar4d_infer_data PRIVATE TBB::tbb)
  target_compile_definitions(radar4d_infer_data PRIVATE RADAR4D_HAVE_TBB)
endif()
# Linked into the network module (a shared object) too.
set_target_properties(radar4d_infer_data PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT RADAR4D_INFER_ONLY)
  # radar4d_infer: reading and writing sensor files (radar PCD, label, camera and thermal PNGs,
  # calibration YAML), making Dataset4d frames, finding recorded sequences.
  add_library(radar4d_infer
    io/radar_pcd.cpp
    io/pcd_header.cpp
    io/recorded_pcd.cpp
    io/calibration_file.cpp
    io/png_codec.cpp
    io/label_png.cpp
    io/image_png.cpp
    dataset/dataset4d_frames.cpp
    dataset/recorded_sequences.cpp
  )
  target_include_directories(radar4d_infer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(radar4d_infer PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(radar4d_infer PUBLIC radar4d_infer_data PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgcodecs opencv_imgproc xtensor yaml-cpp)
  set_target_properties(radar4d_infer PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# TMVA4D networks. The variant table and the loader of the network module need no torch
# (radar4d_networks_api, what the CLI links); the networks (radar4d_model, LibTorch) go into
# libradar4d_networks.so beside the binary, loaded only by commands that need a network, since
# LibTorch spends about 1.2 s initialising when a program starts (infer/model/network_module.hpp).
add_library(radar4d_networks_api
  model/variants.cpp
  model/network_module.cpp
)
set_target_properties(radar4d_networks_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(radar4d_networks_api PUBLIC radar4d_core nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})

# The networks, their checkpoints, fast inference, and training, evaluation and inference over
# Dataset4d (which is why radar4d_infer, linked into the module, is position independent too).
add_library(radar4d_model
  model/tmva4d.cpp
  model/losses.cpp
  model/checkpoint.cpp
  model/torch_save_reader.cpp
  model/inference_net.cpp
  training/samples.cpp
  training/batch_tensors.cpp
  training/training_images.cpp
  training/trainer.cpp
  training/evaluation.cpp
  training/inference.cpp
)
set_target_properties(radar4d_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
# LibTorch's umbrella header takes about 14 s to parse; precompiled once, each of the model's
# sources compiles in half the time (the module, the torch tests and the TMVA4D benchmark reuse it).
# ATen/core/ivalue.h first: clang 14 with libstdc++ 12 in C++20 cannot parse torch.h otherwise
# (c10::List's std::vector<IValue> is instantiated before IValue is complete); GCC does not mind.
target_precompile_headers(radar4d_model PRIVATE <ATen/core/ivalue.h> <torch/torch.h>)
set_source_files_properties(training/samples.cpp training/training_images.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# Predicted masks are compressed and training curves drawn with OpenCV where there is one
# (training/training_images.cpp; the infer-only build stores masks uncompressed, draws no curves).
if(TARGET opencv_imgcodecs)
  target_link_libraries(radar4d_model PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
  # On that file alone: GCC takes the precompiled header only where the definitions are the same.
  set_source_files_properties(training/training_images.cpp PROPERTIES COMPILE_DEFINITIONS RADAR4D_HAVE_OPENCV)
endif()
if(RADAR4D_INFER_ONLY)
  target_link_libraries(radar4d_model PUBLIC radar4d_networks_api radar4d_infer_data ${TORCH_LIBRARIES})
else()
  target_link_libraries(radar4d_model PUBLIC radar4d_networks_api radar4d_infer ${TORCH_LIBRARIES})
endif()

add_library(radar4d_networks MODULE model/network_module_impl.cpp)
target_link_libraries(radar4d_networks PRIVATE radar4d_model)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # clang refuses a precompiled header built with another -fvisibility (GCC takes it).
  target_precompile_headers(radar4d_networks PRIVATE <ATen/core/ivalue.h> <torch/torch.h>)
else()
  target_precompile_headers(radar4d_networks REUSE_FROM radar4d_model)
endif()
set_target_properties(radar4d_networks PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                                                  CXX_VISIBILITY_PRESET hidden)
