# Training, evaluation and inference: samples, normalisation, flips and batches on hand-made
# data (torch-free code, but it lives in radar4d_model), and the tensors of a batch with a few
# training steps that must lower the loss.
radar4d_add_test(test_training_samples SOURCES test_samples.cpp LIBS radar4d_model)
radar4d_add_test(test_training_step SOURCES test_training_step.cpp LIBS radar4d_model)
