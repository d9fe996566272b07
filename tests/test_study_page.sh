#!/usr/bin/env bash
# test_study_page: a study's page at a size the group page used to refuse
# (70 cases > 64): written, its line figures drawing exactly 8 curves a
# panel with the caption saying which 8 of 70, the table of every case on
# plain linked pages (no JavaScript needed), images loading lazily.
set -euo pipefail
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 10 x 7 cases, no analysis, a short integration: seconds
cat > "$tmp/wide.yaml" <<'YAML'
name: wide
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04,
             f: [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.01],
             p: [0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9]}
initial: {xi: 0.01, theta: 0.01}
time: {tau_end: 4, dtau: 0.5}
analysis: {enabled: false}
animation: {enabled: false}
figures: {formats: png, dpi: 60, windows: [2, 4]}
YAML
"$bin" run "$tmp/wide.yaml" -o "$tmp/out" -j2 -q 2>"$tmp/log" || fail "run failed: $(tail -5 "$tmp/log")"
page=$tmp/out/wide.html
[ -f "$page" ] || fail "no study page"
# the time histories: 8 distinct cases in the figure's data, not 9, not 70
th=$tmp/out/wide/fig_time_history.csv
n=$(tail -n +2 "$th" | cut -d'"' -f2 | sort -u | wc -l)
[ "$n" -eq 8 ] || fail "the time-history figure draws $n cases, not 8"
# ... the first and the last among them, and the caption says so
grep -q '^"f = 0.001, p = 0.6"' "$th" || fail "first case not drawn"
grep -q '^"f = 0.01, p = 0.9"' "$th" || fail "last case not drawn"
grep -q '8 of 70 cases shown' "$page" || fail "caption does not say '8 of 70 cases shown'"
grep -q 'evenly spread over the case list, first and last included' "$page" || fail "caption does not say how the 8 were chosen"
# the study section links the table and the CSV
grep -q 'href="wide/study.html"' "$page" || fail "no link to the study table"
[ "$(tail -n +2 "$tmp/out/wide/study.csv" | wc -l)" -eq 70 ] || fail "study.csv has not 70 rows"
# parameter tables: one summarised column, not 70
grep -q 'value (all 70 cases)' "$page" || fail "parameter table not summarised"
grep -q 'varies: 0.001 (first case) … 0.01 (last case)' "$page" || fail "swept f not shown as its range"
# every image but the animation's frame loads lazily
imgs=$(grep -o '<img ' "$page" | wc -l) lazy=$(grep -o 'loading="lazy"' "$page" | wc -l)
[ "$imgs" -ge 1 ] && [ "$imgs" -eq "$lazy" ] || fail "$lazy of $imgs images lazy"
