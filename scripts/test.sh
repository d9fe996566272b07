#!/usr/bin/env bash
# The test job on a fresh Debian 12 machine: install packages, build, run the
# whole ctest suite; then the same tests built with ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
# sanitizer pass: memory errors and undefined behaviour fail the run
bash scripts/build.sh build-asan -DCARTPEND_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j"$(nproc)" --timeout 900 -LE no-sanitize)
