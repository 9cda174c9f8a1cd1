# The install, end to end: `cmake --install` of this build into a temporary prefix,
# an out-of-tree consumer (consumer/) built with find_package(tractionlab) against
# it and run, the example plugin built out of tree against it (a C project) and run by
# the installed CLI, the installed CLI writing frames (the installed frames module and
# the font), and the installed Python package imported from the prefix.
if(TL_SANITIZE)
  string(REPLACE ";" " " _tl_consumer_flags "${TL_SANITIZE_FLAGS}")
else()
  set(_tl_consumer_flags "")
endif()
add_test(NAME install/consumer COMMAND ${CMAKE_COMMAND}
         -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
         -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DFLAGS=${_tl_consumer_flags}"
         -DRENDER=${TL_ENABLE_RENDER}
         "-DPYTHON=$<$<BOOL:${TL_PYTHON}>:${Python3_EXECUTABLE}>" "-DPYDIR=${TL_PYTHON_INSTALL_DIR}"
         -P ${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
set_tests_properties(install/consumer PROPERTIES LABELS install TIMEOUT 300)
