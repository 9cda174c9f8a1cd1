# The example plugins (docs/plugins.md), built into the executable's folder's
# plugins/ (BUILD/src/plugins), where a scenario's `library: NAME` finds them,
# and installed into LIBDIR/tractionlab/plugins.
add_subdirectory(pi_slip)
foreach(t IN ITEMS pi_slip)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/src/plugins")
  if(TL_WERROR)
    target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
  else()
    target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
  install(TARGETS ${t} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tractionlab/plugins)
endforeach()
