#!/usr/bin/env bash
# run.sh CARTPEND SOURCE_DIR: the hostile-input corpus (tests/hostile/).
#
# Every row of expect.tsv (a file of cases/, or a folder of multi/ loaded
# together) and every input made here (a 2 MiB file, /dev/zero, a FIFO, a
# folder, 10^5-deep nesting, a 65536 x 65536 sweep) must, for both `check`
# and `simulate -o`:
#   - exit with the stated status (2: bad case file, 3: bad output folder),
#   - name file:line:col (as listed) and the message in stderr,
#   - write nothing (the working folder stays empty),
#   - take < 1 s of CPU and < 100 MB (GNU time's user + system time and
#     maximum RSS; CPU time, since the test machine may be shared).
# Every file of valid/ ("odd but valid") must pass `check`.
set -uo pipefail
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
dir=$src/tests/hostile
max_s=1.00
max_kb=102400
# a sanitizer build carries its shadow memory and slower code: the bound
# scales (said in the output), the checks do not
if [ -n "${CP_HOSTILE_SANITIZED:-}" ]; then max_s=5.00; max_kb=1048576; fi
max_cs=$((10#${max_s/./}))
shopt -s nullglob dotglob
t=$(mktemp -d /tmp/cp_hostile.XXXXXX)
trap 'rm -rf "$t"' EXIT
mkdir "$t/cwd"
fails=0
n=0
worst_cs=0
worst_kb=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# run_one LABEL STATUS WHERE MESSAGE ARGS...: WHERE is "file:line:col" (or
# several joined by |), relative to the corpus folder; ARGS the command
run_one() {
  local label=$1 want=$2 where=$3 msg=$4 err="" line s kb w okw left
  shift 4
  # builtins only in this loop body: ~350 runs on a loaded machine
  (cd "$t/cwd" && exec /usr/bin/time -f '%U %S %M' -o "$t/time" timeout 20 "$@" > "$t/out" 2> "$t/err")
  local rc=$?
  n=$((n + 1))
  IFS= read -r -d '' err < "$t/err"
  [ "$rc" = "$want" ] || fail "$label: exit status $rc, expected $want: ${err:0:300}"
  if [ -n "$where" ]; then
    okw=0
    IFS='|' read -ra alts <<< "$where"
    for w in "${alts[@]}"; do [[ $err == *"$w:"* ]] && okw=1; done
    [ $okw = 1 ] || fail "$label: stderr lacks '$where:': ${err:0:300}"
  fi
  [ -z "$msg" ] || [[ $err == *"$msg"* ]] || fail "$label: stderr lacks '$msg': ${err:0:300}"
  left=("$t/cwd"/*)
  if [ ${#left[@]} -gt 0 ]; then
    fail "$label: wrote ${left[*]##*/}"
    rm -rf "$t/cwd" && mkdir "$t/cwd"
  fi
  # GNU time writes "Command exited with non-zero status N" first: keep the last line
  # CPU seconds (user + system), not wall time: the machine may be shared
  local u sy
  while read -r line; do [ -n "$line" ] && read -r u sy kb <<< "$line"; done < "$t/time"
  local cs=$((10#${u/./} + 10#${sy/./}))   # "0.03" -> 3 hundredths
  s=$((cs / 100)).$(printf %02d $((cs % 100)))
  [ "$cs" -lt "$max_cs" ] || fail "$label: took $s s (bound $max_s s)"
  [ "$kb" -lt "$max_kb" ] || fail "$label: used $kb kB (bound $max_kb kB)"
  [ "$cs" -gt "$worst_cs" ] && worst_cs=$cs
  [ "$kb" -gt "$worst_kb" ] && worst_kb=$kb
}

# both commands on one input (exit 2 inputs: nothing may be written)
run_case() {
  local label=$1 want=$2 where=$3 msg=$4
  shift 4
  # a sanitizer build (slow starts) runs only simulate: the same loader as check
  [ -n "${CP_HOSTILE_SANITIZED:-}" ] || run_one "$label (check)" "$want" "$where" "$msg" "$bin" -q check "$@"
  run_one "$label (simulate)" "$want" "$where" "$msg" "$bin" -q simulate -o out "$@"
}

# 1. the corpus files, paths absolute so the message's path is known
while IFS=$'\t' read -r file status where msg cls; do
  case $file in '#'* | '') continue ;; esac
  if [ -d "$dir/$file" ]; then
    files=("$dir/$file"/*.yaml)
    wh=""
    IFS='|' read -ra alts <<< "$where"
    for w in "${alts[@]}"; do wh="${wh:+$wh|}$dir/$file/$w"; done
    run_case "$file [$cls]" "$status" "$wh" "$msg" "${files[@]}"
  else
    run_case "$file [$cls]" "$status" "$dir/$file:$where" "$msg" "$dir/$file"
  fi
done < "$dir/expect.tsv"

# 2. inputs that cannot be committed
ok_case="parameters: {mu: 0.1, alpha: 15, K: 0.9}"
{ echo "$ok_case"; head -c $((2 * 1024 * 1024)) /dev/zero | tr '\0' '#'; } > "$t/big.yaml"
run_case "a 2 MiB file" 2 "$t/big.yaml:1:1" "exceeds the limit of 1048576 bytes" "$t/big.yaml"
truncate -s 4G "$t/sparse.yaml"
run_case "a sparse 4 GiB file" 2 "$t/sparse.yaml:1:1" "exceeds the limit" "$t/sparse.yaml"
run_case "/dev/zero" 2 "/dev/zero:1:1" "not a regular file" /dev/zero
ln -s /dev/zero "$t/zero.yaml"
run_case "a link to /dev/zero" 2 "$t/zero.yaml:1:1" "not a regular file" "$t/zero.yaml"
mkfifo "$t/fifo.yaml"
run_case "a FIFO without a writer" 2 "$t/fifo.yaml:1:1" "not a regular file" "$t/fifo.yaml"
mkdir "$t/folder.yaml"
run_case "a folder" 2 "$t/folder.yaml:1:1" "not a regular file" "$t/folder.yaml"
{ printf 'x: '; head -c 100000 /dev/zero | tr '\0' '['; } > "$t/deep.yaml"
run_case "flow lists 10^5 deep" 2 "$t/deep.yaml:1:19" "nesting deeper than 16" "$t/deep.yaml"
seq -s, 0 65535 > "$t/l"
{ printf 'parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: [%s], c2: [%s]}\n' "$(cat "$t/l")" "$(cat "$t/l")"; } > "$t/sq.yaml"
run_case "a 65536 x 65536 sweep" 2 "$t/sq.yaml:1" "more than 100000 YAML nodes" "$t/sq.yaml"
printf 'parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: [%s]}\n' "$(seq -s, 0 299)" > "$t/s300.yaml"
for i in $(seq 1 3); do
  printf 'name: g%d\nparameters: {mu: 0.1, alpha: 15, K: 0.9, c1: [%s]}\n' "$i" "$(seq -s, 0 6999)" > "$t/g$i.yaml"
done
# the case cap holds 20000 cases of ~16 KB each (case.h): these two runs
# get four times the memory bound, every other run keeps it
max_kb_all=$max_kb
max_kb=$((max_kb * 4))
run_one "3 files of 7000 cases (check)" 2 "$t/g3.yaml:2" "more than 20000 cases loaded at once" "$bin" -q check "$t"/g{1..3}.yaml
for i in 1 2; do cp "$t/g$i.yaml" "$t/h$i.yaml"; sed -i "s/^name: g/name: h/" "$t/h$i.yaml"; done
printf 'name: h3\nparameters: {mu: 0.1, alpha: 15, K: 0.9, c1: [%s]}\n' "$(seq -s, 0 5999)" > "$t/h3.yaml"
run_one "7000 + 7000 + 6000 cases: 20000, the cap (check)" 0 "" "" "$bin" -q check "$t"/h{1..3}.yaml
max_kb=$max_kb_all

# 3. output folders that `run` could not use: exit 3, also from check
good="$dir/valid/comments.yaml"
touch "$t/afile"
for cmd in check run; do
  run_one "-o an existing file ($cmd)" 3 "" "exists and is not a folder" "$bin" -q $cmd -o "$t/afile" "$good"
done
mkdir -p "$t/notreport" && echo keep > "$t/notreport/mine.txt"
for cmd in check run; do
  run_one "-o a non-report folder ($cmd)" 3 "" "not a cartpend report" "$bin" -q $cmd -o "$t/notreport" "$good"
done
run_one "-o a file (simulate)" 3 "" "exists and is not a folder" "$bin" -q simulate -o "$t/afile" "$good"
[ "$(cat "$t/notreport/mine.txt")" = keep ] || fail "the non-report folder was changed"

# 4. command-line overrides of case keys: the same bounds, refused by check
run_one "--dpi 20 (check)" 2 "" "--dpi: 20 is outside 50..2400" "$bin" -q check --dpi 20 "$good"
run_one "--width 5mm (check)" 2 "" "--width: 5 is outside 10..1000 mm" "$bin" -q check --width 5mm "$good"
run_one "--formats gif (check)" 2 "" "--formats: expected 'png', 'svg' or 'pdf', got 'gif'" "$bin" -q check --formats gif "$good"
run_one "--backend vulkan (check)" 2 "" "--backend: expected" "$bin" -q check --backend vulkan "$good"
run_one "--dpi 2400 --width 900mm (simulate)" 2 "" "pixels (at most 32767 a side" "$bin" -q simulate -o out --dpi 2400 --width 900mm "$good"

# 5. odd but valid files pass
nvalid=0
for f in "$dir"/valid/*.yaml; do
  nvalid=$((nvalid + 1))
  run_one "valid: $(basename "$f")" 0 "" "" "$bin" -q check "$f"
  [ ! -s "$t/err" ] || fail "valid: $(basename "$f"): $(head -c 300 "$t/err")"
done

echo "hostile: $n runs ($(grep -vc '^#' "$dir/expect.tsv") corpus entries, $nvalid valid files); worst $((worst_cs / 100)).$(printf %02d $((worst_cs % 100))) s CPU, $worst_kb kB (bounds $max_s s, $max_kb kB; 4 × that memory for the two 20000-case cap runs); $fails failed"
[ $fails = 0 ]
