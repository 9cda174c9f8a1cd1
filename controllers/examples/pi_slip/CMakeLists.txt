# The pi_slip plugin. In tree (controllers/examples/CMakeLists.txt adds this
# folder) it links the build's tractionlab::plugin_api; on its own it is the
# out-of-tree example: a C project that finds an installed tractionlab,
#
#   cmake -S controllers/examples/pi_slip -B build-pi -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-pi        # -> build-pi/libpi_slip.so
#
# (tests/install/install.cmake does exactly this against `cmake --install`).
cmake_minimum_required(VERSION 3.20)
if(NOT TARGET tractionlab::plugin_api)
  project(pi_slip LANGUAGES C)
  find_package(tractionlab REQUIRED)
endif()
add_library(pi_slip MODULE pi_slip.c)
# The header only: a plugin links nothing of tractionlab's.
target_link_libraries(pi_slip PRIVATE tractionlab::plugin_api m)
set_target_properties(pi_slip PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                         C_VISIBILITY_PRESET hidden)
