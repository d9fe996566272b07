#!/usr/bin/env bash
# The test job on a fresh Debian 12 machine: install packages, build, run the
# whole ctest suite; then the same tests built with ASan + UBSan.  Every build
# here has -Werror on (users' builds do not: CARTPEND_WERROR defaults OFF), and
# a Release (-O3) build with gcc and a build with clang must be warning-free too.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build -DCARTPEND_WERROR=ON
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
# the builds users run: Release with gcc, and clang; warnings fail them here
bash scripts/build.sh build-release -DCMAKE_BUILD_TYPE=Release -DCARTPEND_WERROR=ON
CC=clang bash scripts/build.sh build-clang -DCARTPEND_WERROR=ON
# sanitizer pass: memory errors and undefined behaviour fail the run
bash scripts/build.sh build-asan -DCARTPEND_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DCARTPEND_WERROR=ON
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j"$(nproc)" --timeout 900 -LE no-sanitize)
