#!/usr/bin/env bash
# test_shard: cartpend run --shard I/N.  Three shards run at once into one
# OUT, each computing only its part; running a shard again computes
# nothing; a plain run afterwards takes every case from the store (computes
# nothing) and its report equals an unsharded run's, timings aside; bad
# --shard values are usage errors.
set -euo pipefail
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
study=$src/tests/data/study/tiny_study.yaml
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" run "$study" -o "$tmp/ref" --no-frames -j2 -q
pids=()
for i in 1 2 3; do
  "$bin" run --shard "$i/3" "$study" -o "$tmp/out" --no-frames -j1 2>"$tmp/shard$i.log" & pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || fail "a shard failed: $(cat "$tmp"/shard*.log)"; done
total=0
for i in 1 2 3; do
  c=$(sed -n 's/.*case(s) are this shard.s: \([0-9]*\) computed.*/\1/p' "$tmp/shard$i.log")
  [ -n "$c" ] || fail "shard $i did not report: $(cat "$tmp/shard$i.log")"
  total=$((total + c))
done
[ "$total" -eq 4 ] || fail "the shards computed $total cases, not 4"
[ "$(find "$tmp/out/.results" -name result.bin | wc -l)" -eq 4 ] || fail "not 4 stored results"
[ ! -e "$tmp/out/index.html" ] || fail "a shard wrote a report"
# a shard run again computes nothing
"$bin" run --shard 2/3 "$study" -o "$tmp/out" --no-frames -j1 2>"$tmp/again.log"
grep -q ": 0 computed" "$tmp/again.log" || fail "shard rerun recomputed: $(cat "$tmp/again.log")"
# the plain run takes all four from the store and writes the report
"$bin" run "$study" -o "$tmp/out" --no-frames -j2 2>"$tmp/plain.log"
[ "$(grep -c "taken from the result store" "$tmp/plain.log")" -eq 4 ] ||
  fail "the plain run recomputed cases: $(cat "$tmp/plain.log")"
grep -q "^sim:\|^analyse: .*branches" "$tmp/plain.log" && fail "the plain run simulated or analysed"
bash "$src/tests/compare_reports.sh" "$tmp/ref" "$tmp/out" || fail "sharded report differs from the unsharded one"
# the study outputs: study.csv (a row per case, the peaks equal summary.json's
# to the last digit), the long-form map CSV, the table page, the maps on the page
csv=$tmp/ref/tiny_study/study.csv
[ "$(wc -l < "$csv")" -eq 5 ] || fail "study.csv: not 4 rows"
head -1 "$csv" | grep -q '^case,f,p,status,peak_a_exact,' || fail "study.csv header: $(head -1 "$csv")"
while IFS=, read -r name f p status rest; do
  want=$(grep -o '"paper34": {[^}]*"peak_a": [-0-9.e]*' "$tmp/ref/data/$name/summary.json" | sed 's/.*"peak_a": //')
  got=$(echo "$rest" | cut -d, -f6)
  [ "$status" = ok ] && [ -n "$want" ] && [ "$got" = "$want" ] || fail "$name: study.csv peak (34) '$got' vs summary.json '$want'"
done < <(tail -n +2 "$csv")
[ "$(wc -l < "$tmp/ref/tiny_study/fig_map_peak_a_paper34.csv")" -eq 5 ] || fail "map CSV not long form (4 rows)"
[ ! -e "$tmp/ref/tiny_study/fig_map_peak_a_exact.png" ] || fail "a map of a quantity no case has"
[ "$(grep -c '<tr><td><a href="../data/' "$tmp/ref/tiny_study/study.html")" -eq 4 ] || fail "study.html: not 4 rows"
grep -q 'fig_map_peak_a_paper34.png' "$tmp/ref/tiny_study.html" || fail "the maps are not on the group page"
# the comparison can fail: a changed number is caught
f=$(cd "$tmp/out/data" && ls -d tiny_study-* | head -1)
sed -i '3s/[0-9]/9/' "$tmp/out/data/$f/steady_paper34.csv"
bash "$src/tests/compare_reports.sh" "$tmp/ref" "$tmp/out" >/dev/null && fail "compare missed a changed file"
# usage errors
set +e
"$bin" simulate --shard 1/2 "$study" -o "$tmp/x" 2>/dev/null; [ $? -eq 2 ] || fail "--shard with simulate accepted"
"$bin" run --shard 3/2 "$study" -o "$tmp/x" 2>/dev/null; [ $? -eq 2 ] || fail "--shard 3/2 accepted"
set -e
[ ! -e "$tmp/x" ] || fail "a usage error wrote output"
echo "test_shard: ok"
