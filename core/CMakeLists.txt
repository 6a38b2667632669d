# Header-only plain data types shared by sim/, infer/, render/ and the CLI.
add_library(radar4d_core INTERFACE)
target_include_directories(radar4d_core INTERFACE ${RADAR4D_ROOT})
target_link_libraries(radar4d_core INTERFACE Eigen3::Eigen)
target_compile_features(radar4d_core INTERFACE cxx_std_20)
