# An out-of-tree user of an installed tractionlab (tests/install/install.cmake
# builds it against `cmake --install BUILD --prefix DIR`).
cmake_minimum_required(VERSION 3.20)
project(tractionlab_consumer LANGUAGES CXX)
find_package(tractionlab REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tractionlab::core)
