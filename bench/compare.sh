#!/usr/bin/env bash
# Benchmark against a previous release: builds REV (default the tag v0.1.0)
# beside the current tree and prints every figure of issue 12 as new/old,
# measured in the same run, with the absolute numbers and each goal met or
# missed.  A benchmark, not a test (timings on a shared machine are noisy:
# medians of paired runs).
#
# usage: bash bench/compare.sh [--quick] [--no-stages] [--base REV] [--keep DIR]
#   --quick      one run of the slow rows instead of three
#   --no-stages  leave out the paper job's CPU seconds per stage (cumulative
#                commands: 5 more runs of each program)
#   --base    the release to compare with (git revision; default v0.1.0)
#   --keep    leave the outputs of both programs in DIR (else a temporary folder)
# The baseline is built once into /tmp/cartpend-bench-base-<commit>/ and reused.
set -euo pipefail
cd "$(dirname "$0")/.."
base=v0.1.0
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base=$2; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
sha=$(git rev-parse --verify "$base^{commit}")
bdir=${CARTPEND_BENCH_BASE:-/tmp/cartpend-bench-base-${sha:0:12}}
if [ ! -x "$bdir/build/cartpend" ]; then
  echo "compare: building $base ($sha) into $bdir" >&2
  rm -rf "$bdir"
  mkdir -p "$bdir/src"
  git archive "$sha" | tar -x -C "$bdir/src"
  bash "$bdir/src/scripts/build.sh" "$bdir/build"
fi
echo "compare: building the current tree into build/" >&2
bash scripts/build.sh build
# measure copies: a rebuild of build/ during the run does not mix programs
snap=$(mktemp -d /tmp/cartpend-compare-new.XXXXXX)
trap 'rm -rf "$snap"' EXIT
cp build/cartpend build/cartpend-engine.so build/bench_render "$snap/" # the program and its engine module (engine.h)
python3 bench/compare.py --old "$bdir/build" --old-src "$bdir/src" --old-name "$base (${sha:0:7})" \
  --new "$snap" --new-src . "${args[@]}"
