#!/usr/bin/env bash
# test_faults.sh CARTPEND SOURCE_DIR: faults during a run, one check per class
# (issue 10's run-side classes; the number in each message is its class):
#   #3  a sweep with still_at: one still per case on the page, every link resolves
#   #5  clean-up touches only folders that carry cartpend's marker naming their pid
#   #6  every cache corruption is detected, recomputed, said in the log; no broken link
#   #7  one bad cache entry does not break later runs
#   #8  a cached re-run keeps OUT/data/<group>/figures/ of sweep groups
#   #13 disk full (file size limit; a small tmpfs) and read-only OUT: exit 3,
#       the previous report byte-identical, nothing left behind
#   #15 no command writes through a symbolic link inside OUT; temporaries of
#       killed commands are removed by the next one (only those)
#   #16 SIGINT/SIGTERM: exit 130/143, staging folder and temporaries removed;
#       simulate into a read-only OUT exits 3
#   two concurrent runs on one OUT; kill -9 at random points of a run.
# Figures (kills, corruptions detected) are printed at the end.
set -uo pipefail
bin=$1
src=$2
self=$(readlink -f "$0")

# ---------------------------------------------------------------- helpers
fails=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
check() { if eval "$2"; then ok; else bad "$1"; fi; }

# a manifest of every file under a folder (hidden ones too), for byte-identity
snap() { (cd "$1" 2> /dev/null && find . -type f -print0 | sort -z | xargs -0r sha256sum); }
# every relative href/src of the pages in $1 resolves; prints the broken ones
links_ok() {
  local page l p rc=0
  for page in "$1"/*.html; do
    [ -f "$page" ] || { echo "no pages in $1"; return 1; }
    while IFS= read -r l; do
      [ -z "$l" ] && continue
      p=$(printf '%b' "${l//%/\\x}")
      [ -e "$1/$p" ] || { echo "$page: '$l'"; rc=1; }
    done < <(grep -oE '(href|src)="[^"#]+' "$page" | sed -E 's/^(href|src)="//' | grep -vE '^(https?:|mailto:|data:)' | sort -u)
  done
  return $rc
}
# a process id that is certainly not running
dead_pid() { (exit 0) & local p=$!; wait $p; echo $p; }
# wait (up to 60 s: a loaded machine) until a glob matches; echo the match
wait_for() {
  local i
  for i in $(seq 1 1200); do
    for f in $1; do [ -e "$f" ] && { echo "$f"; return 0; }; done
    sleep 0.05
  done
  return 1
}
leftovers() { find "$@" -name '.*.tmp.*' 2> /dev/null | wc -l; }

# ---------------------------------------------------------------- the tmpfs part
# Run in a private mount namespace (the mounts vanish with it): a small
# tmpfs that fills up, then the same tmpfs read-only.  Prints "NS pass fail".
if [ "${1:-}" = "--in-namespace" ]; then
  bin=$2 t=$3
  m=$t/mnt
  mkdir -p "$m"
  mount -t tmpfs -o size=3m tmpfs "$m" || { echo "NS-MOUNT-FAILED"; exit 0; }
  out=$m/out
  "$bin" -q run "$t/tiny.yaml" -o "$out" 2> "$t/ns1.log"
  check "#13 tmpfs: first run failed: $(tail -2 "$t/ns1.log")" '[ $? = 0 ]'
  snap "$out" > "$t/ns_before"
  # fill the file system, leaving ~24 kB: the next run fails inside a case
  avail=$(df -B1 --output=avail "$m" | tail -1)
  head -c $((avail - 24576)) /dev/zero > "$m/filler" 2> /dev/null
  "$bin" run --force "$t/tiny.yaml" -o "$out" > "$t/ns2.log" 2>&1
  rc=$?
  check "#13 disk full: exit status $rc, expected 3: $(grep -i error "$t/ns2.log" | head -3)" '[ $rc = 3 ]'
  check "#13 disk full: the log does not say nothing was committed: $(tail -3 "$t/ns2.log")" \
    'grep -q "nothing committed" "$t/ns2.log"'
  snap "$out" > "$t/ns_after"
  check "#13 disk full: the previous report changed" 'cmp -s "$t/ns_before" "$t/ns_after"'
  check "#13 disk full: staging folder left behind" '[ -z "$(ls -d "$m"/out.tmp.* 2> /dev/null)" ]'
  "$bin" -q simulate "$t/tiny.yaml" -o "$m/sim" 2> "$t/ns3.log"
  rc=$?
  check "#13 disk full: simulate exit status $rc, expected 3" '[ $rc = 3 ]'
  check "#15 disk full: simulate left temporaries" '[ "$(leftovers "$m/sim")" = 0 ]'
  rm -f "$m/filler"
  "$bin" -q run "$t/tiny.yaml" -o "$out" 2> "$t/ns4.log"
  check "#13 after the disk is freed the run fails: $(tail -2 "$t/ns4.log")" '[ $? = 0 ]'
  snap "$out" > "$t/ns_before"
  # read-only OUT (#16: README promises exit 3)
  mount -o remount,ro "$m" || { echo "NS $pass $fails"; exit 0; }
  "$bin" -q simulate "$t/tiny.yaml" -o "$out" 2> "$t/ns5.log"
  rc=$?
  check "#16 simulate into a read-only OUT: exit status $rc, expected 3: $(cat "$t/ns5.log")" '[ $rc = 3 ]'
  "$bin" -q run --force "$t/tiny.yaml" -o "$out" 2> "$t/ns6.log"
  rc=$?
  check "#16 run into a read-only OUT: exit status $rc, expected 3: $(cat "$t/ns6.log")" '[ $rc = 3 ]'
  snap "$out" > "$t/ns_after"
  check "#16 read-only: the report changed" 'cmp -s "$t/ns_before" "$t/ns_after"'
  echo "NS $pass $fails"
  exit 0
fi

t=$(mktemp -d /tmp/cp_faults.XXXXXX)
bgpids=()
trap 'for p in "${bgpids[@]}"; do kill -KILL "$p" 2> /dev/null; done; rm -rf "$t"' EXIT
kills=0
kills_before_swap=0
corrupt=0
detected=0

cat > "$t/tiny.yaml" <<'EOF'
name: tiny
parameters: {omega1: 2.5, omega2: 2.1, c1: 0.02, c2: 0.03, M: 1.0, m: 0.1, f: 0.002, p: 0.6}
initial: {xi: 0.05, theta: 0.05}
time: {tau_end: 20, dtau: 0.1}
analysis: {sigma1_points: 21, exact: false}
animation: {width: 64, height: 40, time_unit: tau, start: 0, end: 2, fps: 2, still_at: 1}
figures: {formats: png}
EOF
sed -e 's/^name: tiny/name: sw/' -e 's/omega1: 2.5/omega1: [2.5, 2.7]/' "$t/tiny.yaml" > "$t/sw.yaml"

# a build without a GL back end cannot make frames and stills: say so, and drop them
gl=1
if ! "$bin" -q render "$t/tiny.yaml" -o "$t/probe" 2> "$t/probe.log"; then
  if grep -qiE 'back ?end|osmesa|egl' "$t/probe.log"; then
    gl=0
    echo "NOTE: no OpenGL back end ($(head -1 "$t/probe.log")): frame and still checks not run here" >&2
    sed -i 's/^animation: {/animation: {enabled: false, /' "$t/tiny.yaml" "$t/sw.yaml"
  else
    bad "probe render failed: $(cat "$t/probe.log")"
  fi
fi
T="$t/tiny.yaml"
S="$t/sw.yaml"

# ---------------------------------------------------------------- #3 sweep stills
A=$t/A
"$bin" -q run "$T" "$S" -o "$A" 2> "$t/a1.log"
rc=$?
check "#3 a sweep with still_at: exit status $rc: $(grep error "$t/a1.log" | head -2)" '[ $rc = 0 ]'
if [ $gl = 1 ]; then
  n=$(grep -oE 'src="sw/still[^"]*\.png"' "$A/sw.html" 2> /dev/null | sort -u | wc -l)
  check "#3 the sweep's page shows $n distinct stills, expected 2" '[ "$n" = 2 ]'
fi
check "#3 broken links: $(links_ok "$A")" 'links_ok "$A" > /dev/null'

# ---------------------------------------------------------------- #8 group figures kept
figs_before=$(cd "$A/data/sw/figures" 2> /dev/null && ls | sort | tr '\n' ' ')
"$bin" run "$T" "$S" -o "$A" 2> "$t/a2.log"
check "#8 an unchanged re-run recomputed: $(grep 'case(s):' "$t/a2.log")" \
  'grep -q "3 case(s): 0 computed, 0 from the result store, 3 reused, 0 failed" "$t/a2.log"'
figs_after=$(cd "$A/data/sw/figures" 2> /dev/null && ls | sort | tr '\n' ' ')
check "#8 data/sw/figures/ after a cached re-run: '$figs_after', before: '$figs_before'" \
  '[ -n "$figs_before" ] && [ "$figs_before" = "$figs_after" ]'

# ---------------------------------------------------------------- #6 corruptions
# Each corruption, then a re-run: detected (the log names the file and says
# it recomputes), the file restored, exit 0, no broken link; then unchanged.
corruption() {
  local what=$1 file=$2 action=$3 needle=${4:-$(basename "$2")} size_before
  corrupt=$((corrupt + 1))
  size_before=$(stat -c %s "$A/$file" 2> /dev/null || echo 0)
  eval "$action"
  local bad_sum=$(sha256sum "$A/$file" 2> /dev/null | cut -c1-64)
  "$bin" run "$T" "$S" -o "$A" 2> "$t/c.log"
  local rc=$?
  if grep -E "cache: .*recomput" "$t/c.log" | grep -qF "$needle"; then
    detected=$((detected + 1))
    ok
  else
    bad "#6 $what: not detected (log: $(grep -E 'cache|case\(s\)' "$t/c.log" | head -3))"
  fi
  check "#6 $what: exit status $rc" '[ $rc = 0 ]'
  # restored: there, not the corrupted bytes, about its old size (timings in it vary)
  local size_now=$(stat -c %s "$A/$file" 2> /dev/null || echo 0)
  check "#6 $what: $file not restored (size $size_now, was $size_before)" \
    '[ "$(sha256sum "$A/$file" 2> /dev/null | cut -c1-64)" != "$bad_sum" ] && [ $((size_now * 20)) -ge $((size_before * 19)) ] && [ $((size_now * 20)) -le $((size_before * 21)) ]'
  check "#6 $what: broken links: $(links_ok "$A")" 'links_ok "$A" > /dev/null'
}
corruption "truncated summary.json" data/tiny/summary.json 'truncate -s 100 "$A/data/tiny/summary.json"'
check "#6 summary.json is not valid JSON after the recompute" \
  'python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$A/data/tiny/summary.json"'
corruption "truncated trajectory.csv" "data/sw-omega1=2.7/trajectory.csv" \
  'truncate -s 1000 "$A/data/sw-omega1=2.7/trajectory.csv"'
if [ $gl = 1 ]; then
  corruption "deleted frame" tiny/frames/frame_000003.png 'rm -f "$A/tiny/frames/frame_000003.png"'
  corruption "deleted frame in data/" data/tiny/frames/frame_000002.png 'rm -f "$A/data/tiny/frames/frame_000002.png"'
fi
corruption "deleted data/<case> folder" "data/sw-omega1=2.5/summary.json" 'rm -rf "$A/data/sw-omega1=2.5"' \
  "data/sw-omega1=2.5/"
corruption "a figure replaced by garbage of the same size" tiny/fig_time_history.png \
  'head -c "$(stat -c %s "$A/tiny/fig_time_history.png")" /dev/urandom > "$A/g" && mv "$A/g" "$A/tiny/fig_time_history.png"'
check "#6 the figure is not a valid PNG after the recompute" 'pngcheck -q "$A/tiny/fig_time_history.png" > /dev/null'
corruption "a group figure in data/ replaced by garbage" data/sw/figures/fig_time_history.png \
  'printf garbage > "$A/data/sw/figures/fig_time_history.png"'
"$bin" run "$T" "$S" -o "$A" 2> "$t/c2.log"
check "#7 after the recomputes the next run does not reuse everything: $(grep 'case(s):' "$t/c2.log")" \
  'grep -q "3 case(s): 0 computed, 0 from the result store, 3 reused, 0 failed" "$t/c2.log"'

# ---------------------------------------------------------------- #7 a bad entry
printf 'garbage\n' > "$A/tiny/.entry"
"$bin" run "$T" "$S" -o "$A" 2> "$t/e1.log"
rc=$?
check "#7 a bad cache entry: exit status $rc: $(grep error "$t/e1.log" | head -2)" '[ $rc = 0 ]'
check "#7 a bad cache entry: broken links: $(links_ok "$A")" 'links_ok "$A" > /dev/null'
"$bin" run "$T" "$S" -o "$A" 2> "$t/e2.log"
check "#7 the run after a bad entry: $(grep 'case(s):' "$t/e2.log")" \
  'grep -q "3 case(s): 0 computed, 0 from the result store, 3 reused, 0 failed" "$t/e2.log"'

# ---------------------------------------------------------------- #5 clean-up
D=$t/D
dp=$(dead_pid)
mkdir -p "$D.tmp.$dp" "$D.old.$dp"
echo mine > "$D.tmp.$dp/notes.txt"
echo mine > "$D.old.$dp/notes.txt"
"$bin" -q run "$T" -o "$D" 2> "$t/d1.log"
check "#5 run beside user folders failed: $(tail -2 "$t/d1.log")" '[ $? = 0 ]'
check "#5 a user's folder named OUT.tmp.<dead pid> was deleted" '[ -f "$D.tmp.$dp/notes.txt" ]'
check "#5 a user's folder named OUT.old.<dead pid> was renamed or deleted" '[ -f "$D.old.$dp/notes.txt" ]'
check "#5 OUT is not the new report" '[ -f "$D/index.html" ] && [ ! -f "$D/notes.txt" ]'
# a real leftover (a run killed inside) is still removed by the next run
"$bin" -q run --force "$T" -o "$D" 2> /dev/null &
pid=$!
bgpids+=($pid)
stage=$(wait_for "$D.tmp.$pid/data")
kill -KILL $pid 2> /dev/null
wait $pid 2> /dev/null
check "#5 the killed run left no staging folder to test with" '[ -n "$stage" ] && [ -d "$D.tmp.$pid" ]'
"$bin" -q run "$T" -o "$D" 2> "$t/d2.log"
check "#5 the staging folder of a killed run was not removed" '[ ! -e "$D.tmp.$pid" ]'
check "#5 the user's folders did not survive the second run" '[ -f "$D.tmp.$dp/notes.txt" ] && [ -f "$D.old.$dp/notes.txt" ]'

# ---------------------------------------------------------------- #13 file size limit
E=$t/E
"$bin" -q run "$T" -o "$E" 2> /dev/null
snap "$E" > "$t/e_before"
prlimit --fsize=12000 "$bin" run --force "$T" -o "$E" > "$t/e.log" 2>&1
rc=$?
check "#13 file size limit: exit status $rc, expected 3: $(grep -i error "$t/e.log" | head -2)" '[ $rc = 3 ]'
check "#13 file size limit: the log does not say nothing was committed" 'grep -q "nothing committed" "$t/e.log"'
snap "$E" > "$t/e_after"
check "#13 file size limit: the previous report changed" 'cmp -s "$t/e_before" "$t/e_after"'
check "#13 file size limit: staging folder left" '[ -z "$(ls -d "$E".tmp.* 2> /dev/null)" ]'
prlimit --fsize=12000 "$bin" -q run --shard 1/1 "$T" -o "$t/E2" > "$t/e2.log" 2>&1
rc=$?
check "#13 file size limit: a shard's exit status $rc, expected 3: $(grep -i error "$t/e2.log" | head -2)" '[ $rc = 3 ]'

# ---------------------------------------------------------------- #13, #16 tmpfs: full, read-only
ns=""
for u in "unshare -m --propagation private" "unshare -rm --propagation private"; do
  ns=$($u bash "$self" --in-namespace "$bin" "$t" 2> "$t/ns.err" | tail -1)
  case $ns in NS\ *) break ;; esac
done
case $ns in
  NS\ *)
    read -r _ p f <<< "$ns"
    pass=$((pass + p))
    fails=$((fails + f))
    [ "$f" = 0 ] || cat "$t/ns.err" >&2
    ;;
  *) echo "NOTE: no mount namespace here ($(head -1 "$t/ns.err")): the tmpfs disk-full and read-only checks did not run (the file size limit one did)" >&2 ;;
esac

# ---------------------------------------------------------------- #15 symbolic links in OUT
G=$t/G
mkdir -p "$G" "$t/elsewhere"
ln -s "$t/elsewhere" "$G/tiny"
for cmd in simulate analyse plot render; do
  [ $gl = 0 ] && [ $cmd = render ] && continue
  "$bin" -q $cmd "$T" -o "$G" 2> "$t/g.log"
  rc=$?
  check "#15 $cmd through a linked case folder: exit status $rc, expected 3" '[ $rc = 3 ]'
  check "#15 $cmd through a linked case folder: no message naming the link: $(cat "$t/g.log")" \
    'grep -q "symbolic link" "$t/g.log"'
  check "#15 $cmd wrote outside OUT through a link: $(ls -A "$t/elsewhere" | head -3)" '[ -z "$(ls -A "$t/elsewhere")" ]'
done
if [ $gl = 1 ]; then
  rm "$G/tiny"
  mkdir -p "$G/tiny" "$t/elsewhere2"
  ln -s "$t/elsewhere2" "$G/tiny/frames"
  "$bin" -q render "$T" -o "$G" 2> "$t/g.log"
  rc=$?
  check "#15 render through a linked frames folder: exit status $rc, expected 3" '[ $rc = 3 ]'
  check "#15 render wrote frames outside OUT" '[ -z "$(ls -A "$t/elsewhere2")" ]'
  rm "$G/tiny/frames"
fi
echo precious > "$t/victim.txt"
mkdir -p "$G/tiny"
ln -sf "$t/victim.txt" "$G/tiny/trajectory.csv"
"$bin" -q simulate "$T" -o "$G" 2> "$t/g.log"
check "#15 simulate over a linked file failed: $(cat "$t/g.log")" '[ $? = 0 ]'
check "#15 a linked output file: the link's target was written" '[ "$(cat "$t/victim.txt")" = precious ]'
check "#15 a linked output file was not replaced by a file" '[ -f "$G/tiny/trajectory.csv" ] && [ ! -L "$G/tiny/trajectory.csv" ]'

# ---------------------------------------------------------------- #15 temporaries of killed commands
H=$t/H
"$bin" -q simulate "$T" -o "$H" 2> /dev/null
dp=$(dead_pid)
echo x > "$H/tiny/.trajectory.csv.tmp.$dp.7"
echo x > "$H/tiny/.meta.json.tmp.$$.1"   # a live process's: kept
ln -s "$t/victim.txt" "$H/tiny/.link.tmp.$dp.2"  # not a regular file: kept
echo x > "$H/tiny/notes.tmp.$dp.1"       # not our name: kept
"$bin" -q simulate "$T" -o "$H" 2> /dev/null
check "#15 a dead command's temporary was not removed" '[ ! -e "$H/tiny/.trajectory.csv.tmp.$dp.7" ]'
check "#15 a live process's temporary was removed" '[ -e "$H/tiny/.meta.json.tmp.$$.1" ]'
check "#15 a link named like a temporary was removed" '[ -L "$H/tiny/.link.tmp.$dp.2" ] && [ "$(cat "$t/victim.txt")" = precious ]'
check "#15 a user's file was removed" '[ -e "$H/tiny/notes.tmp.$dp.1" ]'
rm -f "$H/tiny/.meta.json.tmp.$$.1" "$H/tiny/.link.tmp.$dp.2"
cmd=render
[ $gl = 1 ] || cmd=plot
for i in 1 2 3 4; do
  "$bin" -q $cmd --force "$T" -o "$H" 2> /dev/null &
  pid=$!
  bgpids+=($pid)
  sleep "0.$((RANDOM % 6))$((RANDOM % 10))"
  kill -KILL $pid 2> /dev/null && kills=$((kills + 1))
  wait $pid 2> /dev/null
done
"$bin" -q $cmd "$T" -o "$H" 2> /dev/null
check "#15 temporaries left after killed ${cmd}s and a clean one: $(find "$H" -name '.*.tmp.*' | head -3)" \
  '[ "$(leftovers "$H")" = 0 ]'

# ---------------------------------------------------------------- #16 SIGINT, SIGTERM
I=$t/I
"$bin" -q run "$T" -o "$I" 2> /dev/null
snap "$I" > "$t/i_before"
for sig in INT TERM; do
  want=130
  [ $sig = TERM ] && want=143
  # a background job inherits SIGINT ignored; the user's Ctrl-C reaches a foreground one
  env --default-signal=INT "$bin" run --force "$T" -o "$I" 2> "$t/i.log" &
  pid=$!
  bgpids+=($pid)
  check "#16 SIG$sig: the run never reached its first case" 'wait_for "$I.tmp.$pid/data/*/trajectory.csv" > /dev/null'
  kill -$sig $pid
  wait $pid
  rc=$?
  check "#16 SIG$sig: exit status $rc, expected $want: $(tail -2 "$t/i.log")" '[ $rc = $want ]'
  check "#16 SIG$sig: staging folder left" '[ ! -e "$I.tmp.$pid" ]'
  snap "$I" > "$t/i_after"
  check "#16 SIG$sig: the previous report changed" 'cmp -s "$t/i_before" "$t/i_after"'
  check "#16 SIG$sig: the log does not say so" 'grep -q "interrupted by SIG$sig" "$t/i.log"'
done
env --default-signal=INT "$bin" -q render --force "$T" -o "$t/I2" 2> /dev/null &
pid=$!
bgpids+=($pid)
wait_for "$t/I2/tiny/trajectory.csv" > /dev/null
kill -TERM $pid
wait $pid
rc=$?
check "#16 SIGTERM to render: exit status $rc, expected 143 (or 0 if it had finished)" '[ $rc = 143 ] || [ $rc = 0 ]'
check "#16 SIGTERM to render: temporaries left: $(find "$t/I2" -name '.*.tmp.*' | head -3)" '[ "$(leftovers "$t/I2")" = 0 ]'

# ---------------------------------------------------------------- two runs on one OUT
J=$t/J
"$bin" -q run "$T" -o "$J" 2> /dev/null
for round in 1 2; do
  "$bin" run --force "$T" -o "$J" > "$t/j1.log" 2>&1 &
  p1=$!
  "$bin" run --force "$T" -o "$J" > "$t/j2.log" 2>&1 &
  p2=$!
  bgpids+=($p1 $p2)
  wait $p1
  r1=$?
  wait $p2
  r2=$?
  check "concurrent runs (round $round): exit statuses $r1, $r2: $(grep -h error "$t/j1.log" "$t/j2.log" | head -3)" \
    '[ $r1 = 0 ] && [ $r2 = 0 ]'
  check "concurrent runs (round $round): broken links: $(links_ok "$J")" 'links_ok "$J" > /dev/null'
  check "concurrent runs (round $round): pages missing" '[ -f "$J/tiny.html" ] && [ -f "$J/index.html" ]'
  check "concurrent runs (round $round): leftovers beside OUT" '[ -z "$(ls -d "$J".tmp.* "$J".old.* 2> /dev/null)" ]'
done
check "concurrent runs: the second did not wait for the first" 'grep -qh "waiting" "$t/j1.log" "$t/j2.log"'

# ---------------------------------------------------------------- kill -9 at random points
K=$t/K
"$bin" -q run "$T" "$S" -o "$K" 2> /dev/null
snap "$K" > "$t/k_before"
for i in 1 2 3 4 5; do
  "$bin" -q run --force "$T" "$S" -o "$K" 2> /dev/null &
  pid=$!
  bgpids+=($pid)
  sleep "0.$((RANDOM % 10))$((RANDOM % 10))"
  kill -KILL $pid 2> /dev/null
  wait $pid 2> /dev/null
  rc=$?
  snap "$K" > "$t/k_after"
  if [ $rc = 0 ]; then
    # it finished before the kill: the new report, complete
    check "kill -9 #$i (too late): broken links: $(links_ok "$K")" 'links_ok "$K" > /dev/null'
    cp "$t/k_after" "$t/k_before"
  elif cmp -s "$t/k_before" "$t/k_after"; then
    kills=$((kills + 1))
    kills_before_swap=$((kills_before_swap + 1))
    ok
  else
    # killed after the swap: OUT must be a whole report (the swap is one rename)
    kills=$((kills + 1))
    check "kill -9 #$i: OUT changed but is not a complete report: $(links_ok "$K")" \
      'links_ok "$K" > /dev/null && [ -f "$K/tiny.html" ] && [ -f "$K/sw.html" ] && [ -f "$K/.cartpend-report" ]'
    cp "$t/k_after" "$t/k_before"
  fi
done
"$bin" -q run "$T" "$S" -o "$K" 2> /dev/null
check "kill -9: the next run left leftovers: $(ls -d "$K".tmp.* 2> /dev/null)" '[ -z "$(ls -d "$K".tmp.* 2> /dev/null)" ]'

echo "test_faults: ${SECONDS} s; $kills kills ($kills_before_swap before the swap, report byte-identical), $detected of $corrupt cache corruptions detected and recomputed"
echo "test_faults: $pass passed, $fails failed"
[ $fails -eq 0 ]
