#!/usr/bin/env bash
# The sanitizer build: Clang 14 with warnings as errors, AddressSanitizer +
# UndefinedBehaviorSanitizer (float-cast-overflow, no recovery: the first report
# stops the process) on every target, the renderer on, the libFuzzer target; then
# the whole CTest suite under it. Build dir: build-asan/ (TL_ASAN_BUILD).
#   bash .ci/sanitize.sh            configure, build, ctest
#   bash .ci/sanitize.sh build      configure and build only
# Installs what is missing (as root; otherwise prints the apt-get line and stops).
set -euo pipefail
TL_EXTRA_PACKAGES="clang-14 libclang-rt-14-dev llvm-14"  # llvm-14: llvm-symbolizer, llvm-ar
TL_SETUP_NO_BUILD=1
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$TL_ROOT"
TL_ASAN_BUILD="${TL_ASAN_BUILD:-$TL_ROOT/build-asan}"

# Both compilers Clang: a C target (the example and test plugins) built by GCC would link
# GCC's ASan runtime into a process that has Clang's ("incompatible ASan runtimes").
cmake -S "$TL_ROOT" -B "$TL_ASAN_BUILD" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTL_WERROR=ON -DTL_SANITIZE=ON -DTL_FUZZ=ON -DTL_ENABLE_RENDER=ON ${TL_ASAN_CMAKE_ARGS:-} >/dev/null
# The sanitizer runtime options (also for the gtest discovery at build time).
source "$TL_ROOT/.ci/sanitize-env.sh"
cmake --build "$TL_ASAN_BUILD" -j "$(nproc)"
[ "${1:-}" = build ] && exit 0
ctest --test-dir "$TL_ASAN_BUILD" --output-on-failure -j "$(nproc)"
