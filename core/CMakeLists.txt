# Header-only plain data types shared by sim/, infer/, render/ and the CLI.
add_library(radar4d_core INTERFACE)
# The repository root in the build; PREFIX/include/radar4d (the same folders) when installed.
target_include_directories(radar4d_core INTERFACE $<BUILD_INTERFACE:${RADAR4D_ROOT}> $<INSTALL_INTERFACE:include/radar4d>)
target_link_libraries(radar4d_core INTERFACE Eigen3::Eigen)
target_compile_features(radar4d_core INTERFACE cxx_std_20)
