# Golden-image regression: the two-stage image comparison, its failure artifacts, and the
# case.yaml format. OpenCV, yaml-cpp and infer/io (PNG checks) only: no GL, no simulator.
add_library(radar4d_golden
  image_compare.cpp
  golden_case.cpp
)
target_link_libraries(radar4d_golden
  PUBLIC radar4d_core opencv_core
  PRIVATE radar4d_infer
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)
