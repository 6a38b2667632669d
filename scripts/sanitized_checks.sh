#!/usr/bin/env bash
# The second build of the test command: the whole project and its test suite compiled by clang 14
# with AddressSanitizer and UndefinedBehaviorSanitizer (RADAR4D_SANITIZE, every undefined
# behaviour fatal, compiled at -O1 as a unity build: CMakeLists.txt), plus the libFuzzer targets
# of tests/fuzz/; then ctest in that build: the test suite against the sanitized binaries, each
# test program's cases in one process (a sanitized process is slow to start: tests/CMakeLists.txt),
# and a 20-second run of each fuzz target (label fuzz).
#
#   scripts/sanitized_checks.sh [BUILD_DIR]      (default build-asan; after scripts/setup.sh)
#
# Leaks count: LeakSanitizer reports one at exit and the test fails, except those of the
# uninstrumented libraries listed in tests/sanitizers/lsan.supp.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
root=$PWD

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DRADAR4D_SANITIZE=ON -DRADAR4D_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j2

# intercept_tls_get_addr=0: with glibc 2.36, clang 14's LeakSanitizer reads a garbage dynamic-TLS
# range of a LibTorch thread at exit and crashes ("Tracer caught signal 11"); without the
# interception it does not scan dynamic TLS (only a missed pointer there could show a false leak).
# detect_stack_use_after_return is left off: its fake stacks made the heaviest sanitized tests
# about 17 % slower (81 s against 68 s for three of them), and the CI run must stay under 30
# minutes. Heap errors, stack overflows and use after scope are still caught.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/tests/sanitizers/ubsan.supp"
export RADAR4D_FUZZ_ARTIFACTS="$root/$build/fuzz-artifacts"
ctest --test-dir "$build" --output-on-failure -j2
