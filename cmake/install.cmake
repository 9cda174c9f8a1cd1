# `cmake --install BUILD [--prefix DIR]` (included last from the top CMakeLists.txt):
#
#   BINDIR/tractionlab                         the CLI
#   LIBDIR/tractionlab/libtractionlab_frames.so  the frames module (dlopen()ed by the
#                                              CLI for --frames/--video, found relative
#                                              to the executable: src/cli/frames_loader.cpp)
#   LIBDIR/libtl_tire.a, libtl_controllers.a, libtl_core.a
#   INCLUDEDIR/tractionlab/...                 the public headers (tire, controllers, core;
#                                              controller_plugin.h, the plugin ABI in C)
#   LIBDIR/tractionlab/plugins/libpi_slip.so   the example plugin (a scenario's `library: pi_slip`)
#   LIBDIR/cmake/tractionlab/                  the CMake package: find_package(tractionlab)
#                                              gives tractionlab::core, ::tire, ::controllers,
#                                              ::plugin_api (the plugin header only; a C project may use it)
#
# The HUD font is not copied: the renderer reads the Debian package's file at the
# absolute path TL_RENDER_FONT (fonts-dejavu-core, a run-time dependency like
# libOSMesa); the install only checks that it is there.
#
# The static libraries of a Release build hold LTO objects (TL_LTO): they are linked
# with the compiler that built them (the package asks for an LTO link and refuses
# another compiler), or configure with -DTL_LTO=OFF.
include(CMakePackageConfigHelpers)

set(TL_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/tractionlab" CACHE STRING
    "Where the CMake package tractionlab is installed (relative to the prefix)")

# The exported names: tractionlab::core, tractionlab::tire, tractionlab::controllers.
set_target_properties(tl_core PROPERTIES EXPORT_NAME core)
set_target_properties(tl_tire PROPERTIES EXPORT_NAME tire)
set_target_properties(tl_controllers PROPERTIES EXPORT_NAME controllers)
# The libraries link tl_warnings privately: a static library's private links are
# part of its exported link interface, so the (empty outside the build) target is
# exported too.
set_target_properties(tl_warnings PROPERTIES EXPORT_NAME warnings)
# The plugin ABI (header only): tractionlab::plugin_api, for a plugin built out of tree.
set_target_properties(tl_plugin_api PROPERTIES EXPORT_NAME plugin_api)

# LTO objects (LLVM bitcode, GCC's GIMPLE) in the archives: a consumer's link must be
# an LTO link by the same compiler (tractionlabConfig.cmake checks the compiler).
set(TL_INSTALLED_LTO OFF)
if(CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(TL_INSTALLED_LTO ON)
  foreach(t IN ITEMS tl_core tl_tire tl_controllers)
    target_link_options(${t} INTERFACE "$<INSTALL_INTERFACE:${CMAKE_CXX_COMPILE_OPTIONS_IPO}>")
  endforeach()
endif()

install(TARGETS tl_core tl_tire tl_controllers tl_warnings tl_plugin_api EXPORT tractionlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/tire/include/" "${PROJECT_SOURCE_DIR}/controllers/include/"
                  "${PROJECT_SOURCE_DIR}/src/include/"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")

install(TARGETS tractionlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TL_ENABLE_RENDER)
  install(TARGETS tractionlab_frames LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tractionlab)
  install(CODE "
    if(NOT EXISTS \"${TL_RENDER_FONT}\")
      message(WARNING \"The renderer's font ${TL_RENDER_FONT} is missing: --frames/--video will fail \"
                      \"until it is installed (apt-get install fonts-dejavu-core)\")
    endif()")
endif()

install(EXPORT tractionlabTargets NAMESPACE tractionlab:: FILE tractionlabTargets.cmake
        DESTINATION ${TL_INSTALL_CMAKEDIR})
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/tractionlabConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/cmake/tractionlabConfig.cmake"
                              INSTALL_DESTINATION ${TL_INSTALL_CMAKEDIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/cmake/tractionlabConfigVersion.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/cmake/tractionlabConfig.cmake"
              "${PROJECT_BINARY_DIR}/cmake/tractionlabConfigVersion.cmake"
        DESTINATION ${TL_INSTALL_CMAKEDIR})
