# The sanitizers' run-time options for the sanitizer build (source it, then run
# ctest or a binary of build-asan/ by hand):
#   source .ci/sanitize-env.sh && ctest --test-dir build-asan -R scenario/paper
# ASan: leaks checked at exit (third-party suppressions: .ci/lsan.supp), use after
# return and initialisation order checked, the first report ends the process with
# exit status 1. UBSan: every check fatal (also compiled in: -fno-sanitize-recover=all),
# with a stack trace.
_tl_ci="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:strict_string_checks=1:${TL_ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$_tl_ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && command -v llvm-symbolizer-14 >/dev/null 2>&1; then
  export ASAN_SYMBOLIZER_PATH="$(command -v llvm-symbolizer-14)"
fi
unset _tl_ci
