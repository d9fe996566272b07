#!/usr/bin/env bash
# run.sh BUILD_DIR SECONDS [WORKERS]: run both fuzz harnesses for SECONDS each
# on a fresh copy of the seed corpus (shipped cases, the hostile corpus and
# the odd-but-valid files for the loader; the report templates for the
# template engine).  New inputs go to BUILD_DIR/fuzz-corpus-<name>/ (kept, so
# a long run can resume); a crash writes BUILD_DIR/crash-* and fails.
# The smoke test (ctest) runs 3 s each; a long run: see tests/fuzz/README.md.
set -uo pipefail
build=$(cd "$1" && pwd)
secs=$2
workers=${3:-1}
src=$(cd "$(dirname "$0")/../.." && pwd)
rc=0
for f in case tmpl; do
  bin=$build/fuzz_$f
  [ -x "$bin" ] || { echo "FAIL: $bin not built" >&2; exit 1; }
  corpus=$build/fuzz-corpus-$f
  mkdir -p "$corpus"
  seeds=$(mktemp -d /tmp/cp_fuzz_seeds.XXXXXX)
  if [ $f = case ]; then
    cp "$src"/cases/*/*.yaml "$src"/tests/hostile/cases/*.yaml "$seeds"/ 2> /dev/null
    cp "$src"/tests/hostile/valid/*.yaml "$seeds"/ 2> /dev/null
    for d in "$src"/tests/hostile/multi/*/; do cp "$d"*.yaml "$seeds"/ 2> /dev/null; done
    # the corpus has files over libFuzzer's default input size: allow the loader's cap
    maxlen=-max_len=65536
  else
    cp "$src"/templates/*.html "$seeds"/ 2> /dev/null
    maxlen=-max_len=16384
  fi
  log=$build/fuzz_$f.log
  par=""
  [ "$workers" -gt 1 ] && par="-jobs=$workers -workers=$workers"
  # ASAN_OPTIONS: leaks are bugs here too; the fuzzer's own malloc limit bounds memory per input.
  # -timeout is wall time per input: the slowest known input (a file of ~20,000 sweep
  # cases) takes 0.6 s alone but over 5 s at a load of 15, so 20 s flags hangs, not load
  (cd "$build" && ASAN_OPTIONS=detect_leaks=1 "$bin" -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 \
    -dict="$src/tests/fuzz/$f.dict" "$maxlen" -print_final_stats=1 $par "$corpus" "$seeds") > "$log" 2>&1
  r=$?
  [ "$workers" -gt 1 ] && cat "$build"/fuzz-*.log >> "$log" 2> /dev/null
  rm -rf "$seeds"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s += $2} END {print s + 0}')
  echo "fuzz_$f: ${secs}s, $execs executions, exit $r, corpus $(ls "$corpus" | wc -l) files"
  if [ $r -ne 0 ]; then
    echo "FAIL: fuzz_$f (see $log):" >&2
    grep -m5 -E 'ERROR|broken promise|SUMMARY|Test unit written' "$log" >&2
    rc=1
  fi
done
exit $rc
