# Benchmarks: built on demand (`cmake --build build --target benchmarks`), never run as tests.
add_custom_target(benchmarks)
if(TL_ENABLE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
endif()

# Issue 4 (speed and scale): micro-benchmarks, the btRaycastVehicle peer baseline.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(tl_micro_bench micro_bench.cpp)
  target_link_libraries(tl_micro_bench PRIVATE tl_core benchmark::benchmark tl_warnings)
  target_compile_definitions(tl_micro_bench PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(benchmarks tl_micro_bench)
else()
  message(STATUS "Google Benchmark not found (apt-get install libbenchmark-dev): tl_micro_bench not built")
endif()
# Vehicles per world: 1, 4, 16 cars in one world against one world each.
add_executable(tl_fleet_bench fleet_bench.cpp)
target_link_libraries(tl_fleet_bench PRIVATE tl_core tl_warnings)
target_compile_definitions(tl_fleet_bench PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(benchmarks tl_fleet_bench)
add_executable(tl_raycast_vehicle raycast_vehicle.cpp)
target_link_libraries(tl_raycast_vehicle PRIVATE PkgConfig::BULLET)
add_dependencies(benchmarks tl_raycast_vehicle)
# Issue 15 (campaigns): the physics of a sweep's runs alone (bench/sweep_overhead.sh).
add_executable(tl_sweep_overhead sweep_overhead.cpp)
target_link_libraries(tl_sweep_overhead PRIVATE tl_core yaml-cpp tl_warnings)
add_dependencies(benchmarks tl_sweep_overhead)
