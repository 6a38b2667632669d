# render/golden: the image comparison and case.yaml on synthetic inputs, and the comparator
# self-test that perturbs the committed goldens (tests/golden/*/expected.png).
radar4d_add_test(test_image_compare SOURCES test_image_compare.cpp LIBS radar4d_golden opencv_imgcodecs nlohmann_json::nlohmann_json)
radar4d_add_test(test_golden_compare SOURCES test_golden_compare.cpp LIBS radar4d_golden opencv_imgcodecs opencv_imgproc)
