#!/usr/bin/env bash
# Quick start command 2: install what is missing, build and run the whole
# test suite: every test in Release, then the unit tests again under the
# address + undefined-behaviour sanitizers, then the multi-threaded ones
# under the thread sanitizer (docs/development.md, Presets).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --plots  # matplotlib: the plot scripts are tested too
jobs="$(nproc)"

echo "== Release build and full test suite"
scripts/build.sh release
ctest --preset release -j "$jobs"

echo "== Sanitizer build (address + undefined) and unit tests"
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j "$jobs"

echo "== Thread-sanitizer build and the multi-threaded unit tests"
scripts/build.sh tsan
TSAN_OPTIONS=halt_on_error=1 ctest --preset tsan -j "$jobs"
