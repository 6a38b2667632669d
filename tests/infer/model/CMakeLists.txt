# TMVA4D networks: parameter counts against the spec table, state_dict names, forward shapes at
# a small width, the ConvLSTM equations, and `radar4d models --json`.
radar4d_add_test(test_tmva4d SOURCES test_tmva4d.cpp LIBS radar4d_model nlohmann_json::nlohmann_json)
add_dependencies(test_tmva4d radar4d)
# The losses on hand-built inputs.
radar4d_add_test(test_losses SOURCES test_losses.cpp LIBS radar4d_model)
