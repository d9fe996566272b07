#!/usr/bin/env bash
# Wall time of the main job on the paper cases, cold (empty output folder)
# and warm (nothing changed: every group reused from the cache), with the
# CPU seconds, the peak RSS and the per-stage split the run prints.  A
# benchmark, not a test.  bench/compare.sh has the same rows against the
# release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh build
tmp=$(mktemp -d /tmp/cartpend-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
for pass in cold warm; do
  /usr/bin/time -o "$tmp/$pass.time" -f '%e %U %S %M' ./build/cartpend run -o "$tmp/paper" 2> "$tmp/$pass.log" || true
  read -r wall user sys rss < "$tmp/$pass.time"
  printf '%s: %.2f s wall, %.2f CPU-s (user %.2f + sys %.2f), peak RSS %.0f MiB\n' "$pass" "$wall" \
    "$(echo "$user + $sys" | bc -l)" "$user" "$sys" "$(echo "$rss / 1024" | bc -l)"
  grep -E '^run: (stage totals|[0-9]+ case)' "$tmp/$pass.log" | sed 's/^/  /' || true
done
