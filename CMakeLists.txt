cmake_minimum_required(VERSION 3.20)
project(tractionlab VERSION 0.1.0 LANGUAGES C CXX)  # C: the example plugins (docs/plugins.md)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TL_ENABLE_RENDER "Build the OSMesa frame renderer (render/); needs libosmesa6-dev, libfreetype-dev, libpng-dev" ON)
# Warnings are errors only where the compiler is known (CI turns this on, .ci/run):
# another compiler's new warnings must not break a user's build.
option(TL_WERROR "Treat warnings in tractionlab's own code as errors" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer on every target (tests included);
# TL_FUZZ adds the libFuzzer target tests/fuzz (Clang only). See cmake/sanitize.cmake.
option(TL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TL_FUZZ "Build the libFuzzer target tests/fuzz/fuzz_scenario (Clang only)" OFF)
include(GNUInstallDirs)
# Link-time optimisation: the car's force element calls small tire functions in
# another library every wheel and step; inlining them across libraries takes the
# car's step from 5.7-7.4 us to 3.9-4.3 us (docs/benchmarks.md). The output is
# byte-identical (no fast-math; x86-64 without FMA contracts nothing).
option(TL_LTO "Link-time optimisation in Release builds" ON)
if(TL_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND TL_SANITIZE)
  message(STATUS "Link-time optimisation off: TL_SANITIZE is on")
elseif(TL_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT tl_ipo OUTPUT tl_ipo_why LANGUAGES CXX)
  if(tl_ipo)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "Link-time optimisation not supported here: ${tl_ipo_why}")
  endif()
endif()
include(CTest)

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Python bindings (src/python, docs/python.md): Debian's python3, pybind11 and numpy
# (pybind11-dev python3-pybind11 python3-numpy). /usr/bin/python3 by default: a
# pyenv python on PATH has no Debian modules.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  set(PYTHON_EXECUTABLE "${Python3_EXECUTABLE}")  # pybind11's own search uses this one
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND AND TL_SANITIZE)
  # An ASan module cannot be loaded into Debian's (uninstrumented) python3.
  set(_tl_python_default OFF)
  message(STATUS "Python bindings off: TL_SANITIZE is on (an ASan module cannot load into python3)")
elseif(Python3_FOUND AND pybind11_FOUND)
  set(_tl_python_default ON)
else()
  set(_tl_python_default OFF)
  foreach(_v Python3_FOUND pybind11_FOUND)
    if(NOT ${_v})
      set(${_v} NO)
    endif()
  endforeach()
  message(STATUS "Python bindings off: needs Python 3 with numpy and pybind11 (apt-get install python3-dev "
                 "pybind11-dev python3-pybind11 python3-numpy); Python 3 with numpy found: ${Python3_FOUND}, pybind11 found: ${pybind11_FOUND}")
endif()
option(TL_PYTHON "Build the Python module tractionlab (src/python); needs pybind11-dev, python3-numpy" ${_tl_python_default})
if(TL_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "TL_PYTHON=ON needs Python 3 with numpy and pybind11 (apt-get install python3-dev pybind11-dev "
                      "python3-pybind11 python3-numpy), or configure with -DTL_PYTHON=OFF")
endif()

# Warnings for our own targets only (Debian headers come in as SYSTEM includes).
add_library(tl_warnings INTERFACE)
# BUILD_INTERFACE: the installed libraries carry a link-only reference to this
# target (cmake/install.cmake exports it empty), never the flags.
set(tl_warning_flags -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND tl_warning_flags -Wno-restrict)  # GCC 12 false positives in std::string concatenation (GCC bug 105329)
endif()
if(TL_WERROR)
  list(APPEND tl_warning_flags -Werror)
endif()
target_compile_options(tl_warnings INTERFACE "$<BUILD_INTERFACE:${tl_warning_flags}>")
include(cmake/sanitize.cmake)

add_subdirectory(tire)
add_subdirectory(controllers)
if(TL_ENABLE_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(src)
if(TL_PYTHON)
  add_subdirectory(src/python)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
  # Every YAML file under scenarios/ is one CTest test: `tractionlab run FILE`,
  # passing when every `expect:` bound holds (exit 0).
  file(GLOB_RECURSE TL_SCENARIOS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.yaml")
  list(FILTER TL_SCENARIOS EXCLUDE REGEX "/scenarios/presets/")  # presets are data, not tests
  # Known failures: a scenario whose physical bound the model does not meet yet (named
  # with the metric that fails, and in the scenario's comment). Its test passes only
  # while exactly that bound fails; once it holds, the test fails and the entry goes.
  # Scenarios that pass only while exactly the named bound fails ("NAME=metric"): none today
  # (issue 12's baseline locks through real sensing were the last; docs/brakes.md).
  set(TL_KNOWN_FAILURES)
  foreach(scn IN LISTS TL_SCENARIOS)
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}/scenarios" "${scn}")
    string(REGEX REPLACE "\\.yaml$" "" name "${rel}")
    add_test(NAME "scenario/${name}"
             COMMAND tractionlab run "${scn}" --out "${CMAKE_CURRENT_BINARY_DIR}/scenario-out/${name}" --quiet)
    set_tests_properties("scenario/${name}" PROPERTIES LABELS scenario)
    foreach(kf IN LISTS TL_KNOWN_FAILURES)
      if(kf MATCHES "^${name}=(.*)$")
        set_tests_properties("scenario/${name}" PROPERTIES LABELS "scenario;known-failure"
                             PASS_REGULAR_EXPRESSION "expectation failed: ${CMAKE_MATCH_1} = ")
      endif()
    endforeach()
  endforeach()
  add_subdirectory(tests/install)
  if(TL_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()

add_subdirectory(bench EXCLUDE_FROM_ALL)

include(cmake/install.cmake)
