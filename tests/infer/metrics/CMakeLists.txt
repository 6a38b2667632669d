# The paper's metrics on hand-built confusion matrices.
radar4d_add_test(test_segmentation_metrics SOURCES test_segmentation_metrics.cpp LIBS radar4d_infer)
