#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install packages, build, and run
# the whole pipeline on the shipped paper cases into out/paper/ (index.html).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build
./build/cartpend run "$@"
echo "report: $(pwd)/out/paper/index.html"
