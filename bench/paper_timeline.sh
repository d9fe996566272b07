#!/usr/bin/env bash
# paper_timeline.sh OLD_BIN NEW_BIN [N]: the paper job (README's main command,
# cold on an empty OUT, then warm) N times (default 2), old and new
# alternating, each run's wall, CPU (user + sys) and busy fraction of the 2
# cores, the machine's busy fraction meanwhile (the other users' load), and
# for a program with CARTPEND_TRACE the timeline's summary (bench/trace_summary.py).
# On a shared machine wall time follows the others' load: compare CPU-s and
# the timeline's "threads with work" line, which the load does not change.
set -euo pipefail
old=$1
new=$2
n=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d /tmp/cp_timeline.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
busy_s() { awk '/^cpu /{print ($2+$3+$4+$7+$8+$9)/100}' /proc/stat; }
one() { # which bin mode
  local which=$1 bin=$2 mode=$3 out="$tmp/out-$1"
  [ "$mode" = cold ] && rm -rf "$out"
  local m0 m1 load
  load=$(cut -d' ' -f1 /proc/loadavg)
  m0=$(busy_s)
  CARTPEND_TRACE="$tmp/trace-$which.json" /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$bin" -q run -o "$out" > /dev/null 2>&1
  m1=$(busy_s)
  read -r w u s < "$tmp/time"
  python3 - "$which" "$mode" "$w" "$u" "$s" "$m0" "$m1" "$load" "$(nproc)" <<'PY'
import sys
which, mode, w, u, s, m0, m1, load, ncpu = sys.argv[1:]
w, cpu = float(w), float(u) + float(s)
mach = (float(m1) - float(m0)) / (w * int(ncpu))
print(f"{which:>3} {mode}: wall {w:6.2f} s, CPU {cpu:6.2f} s, busy {cpu / (2 * w):.2f} of 2 cores; machine busy {mach:.2f}, load {load}")
PY
  if [ "$mode" = cold ] && [ -s "$tmp/trace-$which.json" ]; then
    python3 "$here/trace_summary.py" "$tmp/trace-$which.json" | grep -E "threads with work" | sed "s/^/    $which timeline:/"
    rm -f "$tmp/trace-$which.json"
  fi
}
for i in $(seq 1 "$n"); do
  for which in old new; do
    bin=$old
    [ "$which" = new ] && bin=$new
    one "$which" "$bin" cold
    one "$which" "$bin" warm
  done
done
