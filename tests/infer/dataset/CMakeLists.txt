# Dataset4d: .npy, splits, masks, statistics, indices (checked by an independent NumPy reader).
radar4d_add_test(test_dataset4d SOURCES test_dataset4d.cpp LIBS radar4d_infer GTest::gmock)
