#!/usr/bin/env bash
# Wall time of the main job on the paper cases, cold (empty output folder)
# and warm (nothing changed: every group reused from the cache), with the
# per-stage split the run prints.  A benchmark, not a test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh build
tmp=$(mktemp -d /tmp/cartpend-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
for pass in cold warm; do
  t0=$(date +%s.%N)
  ./build/cartpend run -o "$tmp/paper" 2> "$tmp/$pass.log" || true
  t1=$(date +%s.%N)
  printf '%s: %.2f s wall\n' "$pass" "$(echo "$t1 - $t0" | bc -l)"
  grep -E '^run: (stage totals|[0-9]+ case)' "$tmp/$pass.log" | sed 's/^/  /'
done
