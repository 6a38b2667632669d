# CLI tests: they run the built radar4d binary as a user would.
# Discover the test cases when ctest runs, so a file added to tests/data/bad_scenes/ is picked
# up without a rebuild (the bad-scene cases are found in that folder at run time).
set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)

radar4d_add_test(test_bad_scenes SOURCES test_bad_scenes.cpp)
add_dependencies(test_bad_scenes radar4d)

radar4d_add_test(test_determinism SOURCES test_determinism.cpp COST 25)
add_dependencies(test_determinism radar4d)

radar4d_add_test(test_cli SOURCES test_cli.cpp COST 30)
add_dependencies(test_cli radar4d)

radar4d_add_test(test_scene_library SOURCES test_scene_library.cpp LIBS radar4d_sim)
add_dependencies(test_scene_library radar4d)

radar4d_add_test(test_simulate_labels SOURCES test_simulate_labels.cpp LIBS radar4d_infer)
add_dependencies(test_simulate_labels radar4d)

radar4d_add_test(test_golden_cli SOURCES test_golden_cli.cpp LIBS nlohmann_json::nlohmann_json COST 10)
add_dependencies(test_golden_cli radar4d)

radar4d_add_test(test_simulate_images SOURCES test_simulate_images.cpp LIBS radar4d_infer nlohmann_json::nlohmann_json)
add_dependencies(test_simulate_images radar4d)

# generate and project end to end (NumPy checks the dataset; shards, resume, recorded layouts).
radar4d_add_test(test_generate SOURCES test_generate.cpp LIBS radar4d_infer GTest::gmock COST 20)
add_dependencies(test_generate radar4d)
# ROS 1 bags end to end (issue 10): simulate --rosbag read by python3-rosbag against the run's
# PCDs, extract and project round trips to generate's heatmaps, compression, determinism.
radar4d_add_test(test_rosbag SOURCES test_rosbag.cpp LIBS GTest::gmock COST 16)
add_dependencies(test_rosbag radar4d)
# train, eval and infer end to end: the acceptance run (CNN-3 at width 1/8 reaches person Dice
# 0.9 on a 20-frame dataset), metrics, predictions NumPy reads, determinism, resume, bad input.
# Label `training` to leave it out (ctest -LE training); it runs by default.
radar4d_add_test(test_train_eval_infer SOURCES test_train_eval_infer.cpp LIBS nlohmann_json::nlohmann_json GTest::gmock
                 LABELS training COST 150)
add_dependencies(test_train_eval_infer radar4d)
# radar4d run end to end with a checkpoint trained in the test (label training, as above).
radar4d_add_test(test_run SOURCES test_run.cpp LIBS radar4d_infer nlohmann_json::nlohmann_json GTest::gmock LABELS training COST 55
                 SHARED_FIXTURE)
add_dependencies(test_run radar4d)

# The infer-only configuration (RADAR4D_INFER_ONLY): it configures with the full build's other
# packages made unfindable, links only LibTorch and the system, and builds its torch-free
# libraries. With RADAR4D_SLOW_TESTS=ON also the whole of it (minutes of LibTorch compiling),
# its binaries' direct dependencies checked, and models, train, eval and infer run.
# A configure-and-compile check of another build tree: the main build runs it, the sanitized one
# (RADAR4D_SANITIZE) has nothing to add.
if(NOT RADAR4D_SANITIZE)
  add_test(NAME infer_only_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_infer_only_build.sh ${RADAR4D_ROOT} ${CMAKE_BINARY_DIR}/infer-only-quick)
  set_tests_properties(infer_only_build PROPERTIES COST 30)
endif()
if(RADAR4D_SLOW_TESTS)
  add_test(NAME infer_only_build_full
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_infer_only_build.sh ${RADAR4D_ROOT} ${CMAKE_BINARY_DIR}/infer-only-full full
                   $<TARGET_FILE:radar4d>)
  set_tests_properties(infer_only_build_full PROPERTIES TIMEOUT 3600 LABELS slow)
endif()

# Faults (issue 9): SIGKILL and resume, and a full disk injected by an LD_PRELOAD library that
# fails writes to regular files with ENOSPC after a byte budget (tests/faults/fail_writes.cpp).
add_library(radar4d_fail_writes SHARED ${CMAKE_CURRENT_SOURCE_DIR}/../faults/fail_writes.cpp)
target_link_libraries(radar4d_fail_writes PRIVATE ${CMAKE_DL_LIBS})
radar4d_add_test(test_faults SOURCES ../faults/test_faults.cpp LIBS GTest::gmock LABELS training COST 20)
target_compile_definitions(test_faults PRIVATE RADAR4D_FAIL_WRITES_LIBRARY="$<TARGET_FILE:radar4d_fail_writes>")
add_dependencies(test_faults radar4d radar4d_fail_writes)

# The progress reports' log lines (app/progress.cpp, compiled in: it is part of the radar4d binary).
radar4d_add_test(test_progress SOURCES test_progress.cpp ${RADAR4D_ROOT}/app/progress.cpp LIBS radar4d_logging)
