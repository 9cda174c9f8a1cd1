# Sanitizer and fuzzing builds (included from the top CMakeLists.txt).
#
# TL_SANITIZE=ON: every target (libraries, the CLI, the renderer module, the
# tests) is compiled and linked with AddressSanitizer and UndefinedBehaviorSanitizer,
# float-cast-overflow included (GCC's -fsanitize=undefined leaves it out), and any
# report stops the process (-fno-sanitize-recover=all), so a ctest run fails on the
# first finding. CI builds it with Clang 14 (.ci/sanitize.sh; GCC accepts the same
# flags, not run in CI); .ci/sanitize-env.sh sets ASAN_OPTIONS/UBSAN_OPTIONS/LSAN_OPTIONS
# (.ci/lsan.supp).
#
# TL_FUZZ=ON (Clang only): tests/fuzz/fuzz_scenario, a libFuzzer target over the
# scenario loader. The loader's sources (src/scenario/) get libFuzzer's coverage
# instrumentation (-fsanitize=fuzzer-no-link) so the fuzzer is guided by them; the
# rest of tl_core is not instrumented, which keeps the test suite at ASan speed.
if(TL_SANITIZE)
  set(TL_SANITIZE_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  # libstdc++'s own checks (operator[] bounds, front() of an empty container ...) too.
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_compile_options(${TL_SANITIZE_FLAGS})
  add_link_options(${TL_SANITIZE_FLAGS})
  message(STATUS "Sanitizers on: ${TL_SANITIZE_FLAGS}")
endif()

if(TL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TL_FUZZ needs Clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                        "(Debian packages clang-14 libclang-rt-14-dev)")
  endif()
  if(NOT TL_SANITIZE)
    message(STATUS "TL_FUZZ without TL_SANITIZE: the fuzz target alone is built with ASan and UBSan")
  endif()
endif()
