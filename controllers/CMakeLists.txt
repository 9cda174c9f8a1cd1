add_library(tl_controllers
  adaptive_smc.cpp
  passthrough.cpp
  bang_bang.cpp
  rule_based.cpp
)
target_include_directories(tl_controllers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tl_controllers PUBLIC cxx_std_20)
target_link_libraries(tl_controllers PUBLIC tl_tire PRIVATE tl_warnings)
add_library(tractionlab::controllers ALIAS tl_controllers)
