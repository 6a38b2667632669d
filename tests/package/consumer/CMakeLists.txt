# A project outside the radar4d build that uses an installation (tests/package/check_install.sh):
#   cmake -S tests/package/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
project(radar4d_consumer LANGUAGES C CXX)

find_package(radar4d 0.1 REQUIRED)

add_executable(radar4d_consumer main.cpp)
target_link_libraries(radar4d_consumer PRIVATE radar4d::sim radar4d::infer radar4d::render)
# The installed scene library and assets (PREFIX/share/radar4d).
target_compile_definitions(radar4d_consumer PRIVATE RADAR4D_CONSUMER_DATA_DIR="${radar4d_DATA_DIR}")
