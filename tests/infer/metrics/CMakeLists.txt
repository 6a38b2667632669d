# The paper's metrics on hand-built confusion matrices.
radar4d_add_test(test_segmentation_metrics SOURCES test_segmentation_metrics.cpp LIBS radar4d_infer)
# The EA view's resolution oracle: against the label pipeline (OpenCV) and a NumPy oracle.
radar4d_add_test(test_resolution_oracle SOURCES test_resolution_oracle.cpp LIBS radar4d_infer)
# The person decision threshold: per-threshold matrices against masks made pixel by pixel.
radar4d_add_test(test_decision_threshold SOURCES test_decision_threshold.cpp LIBS radar4d_infer)
