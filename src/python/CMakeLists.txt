# The Python package tractionlab (docs/python.md): the compiled tractionlab._core
# (pybind11) and the pure-Python modules beside it, laid out in the build tree as
# the installed package is:
#   BUILD/src/python/tractionlab/{__init__.py, errors.py, env.py, _core.*.so}
# so that PYTHONPATH=BUILD/src/python finds it; installed into TL_PYTHON_INSTALL_DIR.
pybind11_add_module(_core MODULE module.cpp
  # compare and sweep call the CLI's own commands (the same folders, byte for byte).
  ${PROJECT_SOURCE_DIR}/src/cli/run_commands.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/sweep_command.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/merge_command.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/options.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/exit_codes.cpp)
target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(_core PRIVATE tl_core yaml-cpp tl_warnings)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tractionlab)

set(TL_PYTHON_SOURCES __init__.py errors.py env.py)
foreach(f IN LISTS TL_PYTHON_SOURCES)
  configure_file(tractionlab/${f} ${CMAKE_CURRENT_BINARY_DIR}/tractionlab/${f} COPYONLY)
endforeach()

# Debian's layout: PREFIX/lib/python3/dist-packages for /usr, else
# PREFIX/lib/python3.X/dist-packages (both on Debian's sys.path for /usr and /usr/local).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_tl_py_dir "lib/python3/dist-packages")
else()
  set(_tl_py_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(TL_PYTHON_INSTALL_DIR "${_tl_py_dir}" CACHE STRING "Where the Python package tractionlab is installed (relative to the prefix)")
install(TARGETS _core LIBRARY DESTINATION ${TL_PYTHON_INSTALL_DIR}/tractionlab)
foreach(f IN LISTS TL_PYTHON_SOURCES)
  install(FILES tractionlab/${f} DESTINATION ${TL_PYTHON_INSTALL_DIR}/tractionlab)
endforeach()

# The module is a shared object: the static libraries it links are built as
# position-independent code when the bindings are on (the CLI's output is unchanged:
# no floating-point difference, tests/tools/snapshot.py).
set_target_properties(tl_core tl_tire tl_controllers PROPERTIES POSITION_INDEPENDENT_CODE ON)
