add_library(tl_controllers
  adaptive_smc.cpp
  passthrough.cpp
  bang_bang.cpp
  rule_based.cpp
  plugin.cpp
)
target_include_directories(tl_controllers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tl_controllers PUBLIC cxx_std_20)
# plugin.cpp: dlopen() of a controller plugin (docs/plugins.md).
target_link_libraries(tl_controllers PUBLIC tl_tire ${CMAKE_DL_LIBS} PRIVATE tl_warnings)
add_library(tractionlab::controllers ALIAS tl_controllers)

# The plugin ABI, header only (tractionlab/controller_plugin.h, C99): what a
# plugin builds against, in tree and installed (find_package(tractionlab)).
add_library(tl_plugin_api INTERFACE)
target_include_directories(tl_plugin_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(tractionlab::plugin_api ALIAS tl_plugin_api)

add_subdirectory(examples)
