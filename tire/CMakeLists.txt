add_library(tl_tire
  magic_formula.cpp
  transient.cpp
  mf_core.cpp
  lateral.cpp
  combined.cpp
  tir.cpp
  mf61.cpp
)
target_include_directories(tl_tire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tl_tire PRIVATE tl_warnings)
add_library(tractionlab::tire ALIAS tl_tire)
