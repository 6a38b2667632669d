# Benchmark programs (plain executables, not tests). Build in Release:
#   cmake -S . -B build-bench -DRADAR4D_BUILD_TESTS=OFF && cmake --build build-bench --target radar4d_sim_bench
#   build-bench/bench/radar4d_sim_bench --threads 2

# Frame rate, ray-stage throughput and a plain-Embree peer on a generated ~1M-triangle mine drift.
# The benchmark is the peer, so it includes Embree itself (the product keeps it behind RayCaster).
add_executable(radar4d_sim_bench sim_bench.cpp)
target_link_libraries(radar4d_sim_bench PRIVATE radar4d_sim embree TBB::tbb)

# Milliseconds per panel and per figure strip on a warm PanelRenderer, with an OpenCV-on-CPU peer
# for the radar panel: build-bench/bench/radar4d_render_bench [SIMULATE_DIR [FRAME]].
add_executable(radar4d_render_bench render_bench.cpp)
target_link_libraries(radar4d_render_bench PRIVATE radar4d_render opencv_imgproc)

# Milliseconds per 5000-point frame for the five heatmap views (binning + resize), single thread,
# beside a cv::resize path and the NumPy reference of the tests run from the same program:
#   build-bench/bench/radar4d_heatmap_bench [--repeats N]
add_executable(radar4d_heatmap_bench heatmap_bench.cpp)
target_link_libraries(radar4d_heatmap_bench PRIVATE radar4d_infer opencv_core opencv_imgproc)
target_include_directories(radar4d_heatmap_bench PRIVATE ${RADAR4D_ROOT})
target_compile_definitions(radar4d_heatmap_bench PRIVATE
  RADAR4D_SOURCE_DIR="${RADAR4D_ROOT}" RADAR4D_PYTHON="/usr/bin/python3")

# Milliseconds per TMVA4D-CNN-5 frame (batch 1, full width and width 1/4) for Tmva4dInference, the
# plain Tmva4dNet and PyTorch eager in Python (bench/tmva4d_peer.py), interleaved in one run:
#   build-bench/bench/radar4d_tmva4d_bench [--rounds N] [--threads N] [--width W]... (--help for more)
add_executable(radar4d_tmva4d_bench tmva4d_bench.cpp)
target_link_libraries(radar4d_tmva4d_bench PRIVATE radar4d_model)
target_precompile_headers(radar4d_tmva4d_bench REUSE_FROM radar4d_model)  # as the torch tests
target_compile_options(radar4d_tmva4d_bench PRIVATE -fPIC)
target_include_directories(radar4d_tmva4d_bench PRIVATE ${RADAR4D_ROOT})
target_compile_definitions(radar4d_tmva4d_bench PRIVATE
  RADAR4D_SOURCE_DIR="${RADAR4D_ROOT}" RADAR4D_PYTHON="/usr/bin/python3")
