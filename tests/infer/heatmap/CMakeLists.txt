# The five-view heatmaps: exact small cases, bit-identity of the resize with cv::resize, and the
# whole projection against an independent NumPy implementation (reference_projection.py).
radar4d_add_test(test_heatmaps SOURCES test_heatmaps.cpp
  LIBS radar4d_infer opencv_core opencv_imgproc nlohmann_json::nlohmann_json)
