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

# the result store is keyed by each case's own values: editing one swept
# value (f = 0.005 -> 0.0055) recomputes its 7 cases and takes the other 63
# from the store, and the report equals a fresh run of the edited file
sed -i 's/0.004, 0.005, 0.006/0.004, 0.0055, 0.006/' "$tmp/wide.yaml"
grep -q 0.0055 "$tmp/wide.yaml" || fail "the edit did not apply"
"$bin" run "$tmp/wide.yaml" -o "$tmp/out" -j2 2>"$tmp/edit.log" || fail "edited run failed: $(tail -5 "$tmp/edit.log")"
taken=$(grep -c 'taken from the result store' "$tmp/edit.log" || true)
simulated=$(grep -c '^sim: ' "$tmp/edit.log" || true)
[ "$taken" -eq 63 ] || fail "$taken cases taken from the store, not 63"
[ "$simulated" -eq 7 ] || fail "$simulated cases simulated, not 7"
[ "$(grep '^sim: ' "$tmp/edit.log" | grep -vc 'wide-f=0.0055-' || true)" -eq 0 ] || fail "an unchanged case was simulated"
"$bin" run "$tmp/wide.yaml" -o "$tmp/fresh" -j2 -q 2>/dev/null || fail "fresh run failed"
bash "$src/tests/compare_reports.sh" "$tmp/fresh" "$tmp/out" || fail "the partly reused report differs from a fresh one"

# figures.cases: the cases' own figures (here the MMS one) only where asked;
# a 9-case study draws the first case's by default ("auto"), a list draws those
cat > "$tmp/nine.yaml" <<'YAML'
name: nine
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: [0.002, 0.004, 0.006], p: [0.6, 0.7, 0.8]}
initial: {xi: 0.01, theta: 0.01}
time: {tau_end: 4, dtau: 0.5}
analysis: {exact: false, sigma1_points: 11}
animation: {enabled: false}
figures: {formats: png, dpi: 60, windows: [2, 4]}
YAML
mms() { find "$1" -name 'fig_mms_vs_exact*.png' -printf '%f\n' | sort -u | tr '\n' ' '; }
"$bin" run "$tmp/nine.yaml" -o "$tmp/n1" -j2 -q 2>/dev/null || fail "nine: run failed"
[ "$(mms "$tmp/n1/nine")" = "fig_mms_vs_exact_nine-f=0.002-p=0.6.png " ] || fail "auto drew MMS figures of: $(mms "$tmp/n1/nine")"
sed -i 's/figures: {formats: png,/figures: {cases: [2, 7], formats: png,/' "$tmp/nine.yaml"
"$bin" run "$tmp/nine.yaml" -o "$tmp/n2" -j2 -q 2>/dev/null || fail "nine: run with cases failed"
[ "$(mms "$tmp/n2/nine")" = "fig_mms_vs_exact_nine-f=0.002-p=0.8.png fig_mms_vs_exact_nine-f=0.006-p=0.7.png " ] ||
  fail "cases [2, 7] drew MMS figures of: $(mms "$tmp/n2/nine")"
[ "$(grep -c 'fig_mms_vs_exact' "$tmp/n2/nine.html")" -ge 2 ] || fail "the page does not show the two MMS figures"
# a case that does not exist, a word that is not a selection: load errors at the key
sed -i 's/cases: \[2, 7\]/cases: [2, 9]/' "$tmp/nine.yaml"
rc=0; "$bin" check "$tmp/nine.yaml" 2>"$tmp/bad.log" || rc=$?
[ $rc -eq 2 ] && grep -q "nine.yaml:7:18: 'cases': case 9 does not exist (the file has 9 cases, 0 to 8)" "$tmp/bad.log" ||
  fail "index 9: exit $rc: $(cat "$tmp/bad.log")"
sed -i 's/cases: \[2, 9\]/cases: frist/' "$tmp/nine.yaml"
rc=0; "$bin" check "$tmp/nine.yaml" 2>"$tmp/bad.log" || rc=$?
[ $rc -eq 2 ] && grep -q "nine.yaml:7:18: 'cases': expected first, all, none, auto or case indices from 0, got 'frist'" "$tmp/bad.log" ||
  fail "frist: exit $rc: $(cat "$tmp/bad.log")"

# animation.cases: frames of the second case only, and the page plays them
# (scripts/setup.sh installs the OpenGL back ends: no GL here is a failure)
cat > "$tmp/two.yaml" <<'YAML'
name: two
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: [0.002, 0.004], p: 0.7}
time: {tau_end: 4, dtau: 0.5}
analysis: {enabled: false}
animation: {width: 32, height: 24, time_unit: tau, start: 0, end: 1, fps: 2, cases: [1]}
figures: {formats: png, dpi: 60, windows: [2, 4]}
YAML
"$bin" run "$tmp/two.yaml" -o "$tmp/two" -j2 -q 2>"$tmp/two.log" || fail "two: $(tail -3 "$tmp/two.log")"
[ "$(find "$tmp/two/data" -name 'frame_*.png' | sed 's#.*/data/##; s#/frames/.*##' | sort -u)" = "two-f=0.004" ] ||
  fail "frames rendered for: $(find "$tmp/two/data" -name 'frame_*.png' | sed 's#.*/data/##; s#/frames/.*##' | sort -u)"
[ "$(grep -c 'two/frames/frame_0' "$tmp/two/two.html")" -ge 3 ] || fail "the page does not play case 1's frames"

# the integration's largest |xi| and |theta| in study.csv, against the case's
# own trajectory.csv (a second reading of the same numbers, printed at %.17g)
csv=$tmp/fresh/wide/study.csv
for c in 'wide-f=0.003-p=0.75' 'wide-f=0.01-p=0.9'; do
  want=$(awk -F, '!/^#/ && $1 != "tau" { x = $2 < 0 ? -$2 : $2; t = $4 < 0 ? -$4 : $4; if (x > mx) mx = x; if (t > mt) mt = t }
                  END { printf "%.12g %.12g", mx, mt }' "$tmp/fresh/data/$c/trajectory.csv")
  got=$(awk -F, -v c="$c" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i }
                           $1 == c { printf "%.12g %.12g", $col["sim_max_xi"], $col["sim_max_theta"] }' "$csv")
  [ -n "$got" ] && [ "$got" = "$want" ] || fail "$c: study.csv max |xi|, |theta| = '$got', trajectory.csv gives '$want'"
done
# no analysis: the table links each case's meta.json and has no column of numbers no case has
grep -q 'href="../data/wide-f=0.001-p=0.6/meta.json"' "$tmp/fresh/wide/study.html" || fail "table does not link meta.json"
grep -q '<th>peak_a_exact</th>' "$tmp/fresh/wide/study.html" && fail "table shows a column no case has"
true

# the index card: the swept keys as counts and ranges (not 70 repeated values), a map as thumbnail
idx=$tmp/fresh/index.html
grep -q '10 values, 0.001 … 0.01' "$idx" || fail "index card does not give f's range"
grep -q '<dd>0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9</dd>\|7 values, 0.6 … 0.9' "$idx" || fail "index card does not give p's values"
grep -q 'src="wide/fig_map_sim_max_xi.png"' "$idx" || fail "the index thumbnail is not the first map"
grep -q 'Study map: Largest |ξ| of the integrated trajectory' "$tmp/fresh/wide.html" || fail "a map's title does not name its quantity"
grep -q '<dt>f, p</dt>' "$idx" && fail "index card shows the first case's f, p although both are swept"
grep -q '<dt>c1, c2</dt>' "$idx" || fail "index card lacks the unswept c1, c2"
true
