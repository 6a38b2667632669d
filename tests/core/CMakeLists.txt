radar4d_add_test(test_core
  SOURCES test_random.cpp
  LIBS radar4d_core)
