find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(tl_tests
  tire/magic_formula_test.cpp
  tire/transient_test.cpp
  tire/lateral_test.cpp
  tire/combined_test.cpp
  controllers/adaptive_smc_test.cpp
  controllers/baselines_test.cpp
  src/scenario_test.cpp
  src/quarter_car_test.cpp
  src/simulation_test.cpp
  src/car_test.cpp
  src/csv_writer_test.cpp
)
target_link_libraries(tl_tests PRIVATE tl_core tl_tire tl_controllers GTest::gtest_main tl_warnings)
target_compile_definitions(tl_tests PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tl_tests DISCOVERY_TIMEOUT 60)

# No allocation per step: its own executable (it counts every operator new).
add_executable(tl_alloc_test src/alloc_test.cpp)
target_link_libraries(tl_alloc_test PRIVATE tl_core GTest::gtest_main tl_warnings)
target_compile_definitions(tl_alloc_test PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# GCC 12 at -O2 (RelWithDebInfo) takes the replaced operator new for the built-in one
# and warns that the replaced operator delete free()s its memory: a false positive.
target_compile_options(tl_alloc_test PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
gtest_discover_tests(tl_alloc_test DISCOVERY_TIMEOUT 60)

# The CLI's contract: exit codes, messages naming FILE:LINE:COL, nothing written on bad input.
add_test(NAME cli/bad_input COMMAND ${CMAKE_COMMAND}
         -DTL=$<TARGET_FILE:tractionlab> -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-bad-input
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.cmake)

if(TL_ENABLE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

add_subdirectory(sweep)
