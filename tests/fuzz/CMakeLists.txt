# libFuzzer target over the scenario loader (TL_FUZZ=ON, Clang only; cmake/sanitize.cmake).
# Run it with tests/fuzz/run.sh (seeds: scenarios/ and corpus/, the reproductions).
set(_tl_fuzz_flags -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all)
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_compile_options(fuzz_scenario PRIVATE ${_tl_fuzz_flags})
target_link_options(fuzz_scenario PRIVATE ${_tl_fuzz_flags})
target_link_libraries(fuzz_scenario PRIVATE tl_core tl_warnings)

# Coverage for the fuzzer's guidance: the loader's own sources (src/scenario/),
# not the rest of tl_core (the test suite in this build keeps ASan speed).
file(GLOB _tl_loader_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/scenario/*.cpp")
set_source_files_properties(${_tl_loader_sources} TARGET_DIRECTORY tl_core
                            PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
