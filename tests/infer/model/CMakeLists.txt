# TMVA4D networks: parameter counts against the spec table, state_dict names, forward shapes at
# a small width, the ConvLSTM equations, and `radar4d models --json`.
radar4d_add_test(test_tmva4d SOURCES test_tmva4d.cpp LIBS radar4d_model nlohmann_json::nlohmann_json COST 14)
add_dependencies(test_tmva4d radar4d)
# The losses on hand-built inputs.
radar4d_add_test(test_losses SOURCES test_losses.cpp LIBS radar4d_model)
# Fast inference (Tmva4dInference) against Tmva4dNet in eval mode: all eight variants, full-width CNN-5.
radar4d_add_test(test_inference_net SOURCES test_inference_net.cpp LIBS radar4d_model COST 45)
# Checkpoints: parity with a PyTorch model written from the spec (tmva4d_reference.py, run with
# /usr/bin/python3), state_dict interchange both ways, the native format, bad files, and
# `radar4d models import|export|show`.
radar4d_add_test(test_checkpoint SOURCES test_checkpoint.cpp LIBS radar4d_model nlohmann_json::nlohmann_json COST 23)
add_dependencies(test_checkpoint radar4d)
