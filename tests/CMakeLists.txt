find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(tl_tests
  tire/magic_formula_test.cpp
  tire/transient_test.cpp
  tire/lateral_test.cpp
  tire/combined_test.cpp
  tire/tir_test.cpp
  tire/mf61_test.cpp
  tire/table_test.cpp
  tire/per_axle_test.cpp
  controllers/adaptive_smc_test.cpp
  controllers/baselines_test.cpp
  src/scenario_test.cpp
  src/quarter_car_test.cpp
  src/tir_tire_test.cpp
  src/simulation_test.cpp
  src/car_test.cpp
  src/csv_writer_test.cpp
  src/sensors_test.cpp
  src/mirror_test.cpp
  src/brake_actuator_test.cpp
  src/standstill_test.cpp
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

# The audit's hostile scenario inputs (issue 10): refused with a located message, nothing written.
add_test(NAME cli/hostile_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-hostile-input)

# The key tables of docs/scenarios.md are the schema the loader reads with.
add_test(NAME docs/schema COMMAND ${CMAKE_COMMAND}
         -DTL=$<TARGET_FILE:tractionlab> -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/schema_docs.cmake)
# src/io and the gnuplot helper; the CLI's option parser and exit-code table (compiled
# from src/cli, which is the executable's own code).
add_executable(tl_io_tests io/io_test.cpp cli/cli_units_test.cpp
               ${PROJECT_SOURCE_DIR}/src/cli/exit_codes.cpp ${PROJECT_SOURCE_DIR}/src/cli/options.cpp)
target_include_directories(tl_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tl_io_tests PRIVATE tl_core yaml-cpp GTest::gtest_main tl_warnings)
gtest_discover_tests(tl_io_tests DISCOVERY_TIMEOUT 60)
# io::shortest_chars against std::to_chars on random and edge-class doubles (its own
# executable: `tl_shortest_check N` runs N values a class; docs/benchmarks.md, issue 11).
add_executable(tl_shortest_check io/shortest_check.cpp)
target_link_libraries(tl_shortest_check PRIVATE tl_core tl_warnings)
add_test(NAME io/shortest_check COMMAND tl_shortest_check 300000 11)

# Outputs and the shell: --out names that are shell and gnuplot syntax, a planted
# symlink, unwritable --out, a full disk, stdout to /dev/full, every exit status.
add_test(NAME cli/io_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/io_errors.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-io-errors)
set_tests_properties(cli/io_errors PROPERTIES TIMEOUT 120)
add_test(NAME cli/output_folders COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_folders.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-output-folders)
set_tests_properties(cli/output_folders PROPERTIES TIMEOUT 120)
# tractionlab tire: values against the Python MF 6.1 and eq. (9), --plot, bad rows.
add_test(NAME cli/tire_cmd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tire_cmd.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-tire-cmd)
set_tests_properties(cli/tire_cmd PROPERTIES TIMEOUT 120)
# Issue 12's 3 % v_ref figure over sensors.seed 1..8 on the car stops where it holds
# (docs/sensors.md, "Robustness to the sensor seed") and on adaptive_smc's hydraulic dry, wet and
# snow stops (scenarios/hydraulic/sensors-car-*), with a control run over it for each.
add_test(NAME sensors/seed_robustness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sensors/seed_robustness.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sensors-seed-robustness)
set_tests_properties(sensors/seed_robustness PROPERTIES TIMEOUT 600)
# Issue 12's figure for adaptive_smc with real sensors and the hydraulic modulator: within 5 % of
# the same law with ideal sensing and torque actuation, braking with the same pedal (wet, snow; dry a
# known miss, 5.1 %), no lock while active (and split-mu, mu-jump), sensors.seed 1..4; a control run
# without hold_speed must lock.
add_test(NAME sensors/hydraulic_smc_figure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sensors/hydraulic_smc_figure.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sensors-hydraulic-smc-figure)
set_tests_properties(sensors/hydraulic_smc_figure PROPERTIES TIMEOUT 300)
if(TL_ENABLE_RENDER AND TARGET tractionlab_frames)
  add_test(NAME cli/frames_module COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/frames_module.sh $<TARGET_FILE:tractionlab>
           $<TARGET_FILE:tractionlab_frames> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-frames-module)
  set_tests_properties(cli/frames_module PROPERTIES TIMEOUT 60)
  add_test(NAME cli/frame_paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/frame_paths.sh $<TARGET_FILE:tractionlab>
           ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-frame-paths)
  set_tests_properties(cli/frame_paths PROPERTIES TIMEOUT 60)
endif()

if(TL_ENABLE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

add_subdirectory(sweep)

# The Python package (src/python, docs/python.md) with pytest (python3-pytest): one
# CTest test per file, the package found in the build tree.
if(TL_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _tl_no_pytest OUTPUT_QUIET ERROR_QUIET)
endif()
file(GLOB TL_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(t IN LISTS TL_PYTHON_TESTS)
  get_filename_component(name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  if(TL_PYTHON AND _tl_no_pytest EQUAL 0)
    add_test(NAME python/${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python/${name} PROPERTIES TIMEOUT 300 LABELS python ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/src/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;TL_CLI=$<TARGET_FILE:tractionlab>;TL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  else()
    set(_why "the Python bindings are off (TL_PYTHON=OFF: pybind11-dev python3-pybind11 python3-numpy missing, or TL_SANITIZE)")
    if(TL_PYTHON)
      set(_why "pytest or numpy is missing for ${Python3_EXECUTABLE} (apt-get install python3-pytest python3-numpy)")
    endif()
    add_test(NAME python/${name} COMMAND sh -c "echo 'skipped: ${_why}'; exit 77")
    set_tests_properties(python/${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
  endif()
endforeach()
add_subdirectory(cli/plugins)
