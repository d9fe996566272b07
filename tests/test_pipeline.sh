#!/usr/bin/env bash
# test_pipeline.sh CARTPEND SOURCE_DIR: `cartpend run` end to end on small cases:
#  - the report: every page valid HTML (tidy), every link and image resolves;
#  - in a real browser (headless Chromium, when installed): no console errors,
#    failed loads or undecoded images, the player plays;
#  - the cache: an unchanged re-run recomputes nothing, an edited case recomputes;
#  - atomicity: a run killed with SIGKILL leaves the previous report byte-identical;
#  - bad animation input: a clear error, non-zero exit, the previous report kept;
#  - the timeline (CARTPEND_TRACE): valid trace-event JSON, balanced spans, every stage once.
set -uo pipefail
bin=$1
src=$2
t=$(mktemp -d /tmp/cp_pipeline.XXXXXX)
trap 'rm -rf "$t"' EXIT
fails=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

mkdir -p "$t/cases"
cat > "$t/cases/small.yaml" <<'EOF'
# a dimensionless case with everything on but the slow parts
name: small
title: "A small dimensionless case <b>not bold</b>"
parameters: {mu: 0.05, alpha: 1.0, K: 1.4142, c1: 0.02, c2: 0.015, f: 0.0025, p: 0.6}
initial: {xi: 0.05, theta: 0.05}
time: {tau_end: 60, dtau: 0.05}
animation: {width: 160, height: 96, time_unit: tau, start: 0, end: 4, fps: 2, still_at: 1}
figures: {formats: "png,svg"}
EOF
cat > "$t/cases/sweep.yaml" <<'EOF'
name: sweep
parameters: {omega1: [2.5, 2.7], omega2: 2.1, c1: 0.03, c2: 0.03, M: 1, m: 0.1, f: 0.005, p: 1.0}
initial: {xi: 0.02, theta: 0.05}
time: {tau_end: 40, dtau: 0.1}
analysis: {sigma1_points: 41}
animation: {width: 128, height: 80, time_unit: seconds, start: 0, end: 2, fps: 3}
figures: {formats: png}
EOF
out="$t/out"

# a build without an OpenGL back end (CARTPEND_WITH_OSMESA/EGL off, or none
# usable here) tests everything but the frames: say so, and turn them off
printf 'name: probe\nparameters: {mu: 0.05, alpha: 1, K: 1.4}\ntime: {tau_end: 2}\nanalysis: {enabled: false}\nanimation: {width: 32, height: 32, time_unit: tau, start: 0, end: 0, fps: 1}\n' > "$t/probe.yaml"
gl=1
if ! "$bin" -q render "$t/probe.yaml" -o "$t/probe" 2> "$t/probe.log"; then
  if grep -qiE 'back ?end|osmesa|egl' "$t/probe.log"; then
    gl=0
    echo "NOTE: no OpenGL back end ($(head -1 "$t/probe.log")): frames not tested here" >&2
    sed -i 's/^animation: {/animation: {enabled: false, /' "$t/cases/small.yaml" "$t/cases/sweep.yaml"
  else
    bad "probe render failed: $(cat "$t/probe.log")"
  fi
fi

# 1. a first run, its timeline traced (CARTPEND_TRACE)
if CARTPEND_TRACE="$t/trace.json" "$bin" -q run -j2 "$t/cases/small.yaml" "$t/cases/sweep.yaml" -o "$out" 2> "$t/run1.log"; then ok; else bad "first run failed: $(tail -3 "$t/run1.log")"; fi
# the trace: valid JSON, balanced and nested spans, each case's stages once, each group's stages once
fr=""
[ $gl = 1 ] && fr=",frames"
if python3 "$src/tests/trace_check.py" "$t/trace.json" 2 "small:simulate,analysis,figures$fr,store put" \
  "sweep-omega1=2.5:simulate,analysis,figures$fr" "sweep-omega1=2.7:simulate,analysis,figures$fr" \
  "small:plot,report,cache" "sweep:plot,report,study,cache" > "$t/trace_check.log" 2>&1; then ok
else bad "trace: $(head -5 "$t/trace_check.log")"; fi
ls -a "$t" | grep -q '\.trace\.json\.tmp' && bad "trace: a temporary file left beside it" || ok
stills=small/still.png
[ $gl = 1 ] || stills=""
for f in index.html small.html sweep.html style.css $stills; do
  [ -f "$out/$f" ] && ok || bad "missing $out/$f"
done
if [ $gl = 1 ]; then
  nframes=$(ls "$out/small/frames" 2>/dev/null | grep -c '^frame_.*\.png$')
  [ "$nframes" = 9 ] && ok || bad "expected 9 frames of 'small', found $nframes"
fi
grep -q '&lt;b&gt;not bold&lt;/b&gt;' "$out/small.html" && ok || bad "title markup was not escaped"

# 2. valid HTML; every relative link and image resolves
for page in "$out"/*.html; do
  # tidy 5.8 predates the img attribute loading="lazy" (HTML living standard): only that warning is allowed
  tidy -q -e "$page" 2>&1 | grep -v 'proprietary attribute "loading"' > "$t/tidy.txt"
  if [ ! -s "$t/tidy.txt" ]; then ok; else bad "tidy: $page: $(head -5 "$t/tidy.txt")"; fi
  links=$(grep -oE '(href|src)="[^"#]+' "$page" | sed -E 's/^(href|src)="//' | grep -vE '^(https?:|mailto:|data:)' | sort -u)
  while IFS= read -r l; do
    [ -z "$l" ] && continue
    p=$(printf '%b' "${l//%/\\x}")
    [ -e "$out/$p" ] && ok || bad "$page: link '$l' does not resolve"
  done <<< "$links"
done
grep -rlE '(href|src)="(/|file:)' "$out"/*.html > /dev/null && bad "absolute links in the report" || ok

# the theory document is in the report, and every cited section lands on its anchor
[ -f "$out/theory.html" ] && ok || bad "missing $out/theory.html"
grep -q 'href="theory.html#' "$out/small.html" && ok || bad "small.html cites no section of theory.html"
for a in $(grep -ohE 'href="theory\.html#[^"]+"' "$out"/*.html | sed -E 's/.*#([^"]+)"/\1/' | sort -u); do
  grep -q "id=\"$a\"" "$out/theory.html" && ok || bad "theory.html has no anchor '$a'"
done

# 3. in a real browser
if command -v node > /dev/null && [ -x /usr/bin/chromium ] && [ -d "$src/tests/browser/node_modules/playwright-core" ]; then
  if node "$src/tests/browser/report_browser.mjs" --any "$out" "$t/shots" > "$t/browser.log" 2>&1; then ok
  else bad "browser: $(tail -5 "$t/browser.log")"; fi
else
  echo "SKIPPED the browser part: node, chromium or playwright-core missing (run scripts/setup.sh)" >&2
fi

# 4. the cache: unchanged -> nothing recomputed; an edited file -> only it
"$bin" run "$t/cases/small.yaml" "$t/cases/sweep.yaml" -o "$out" 2> "$t/run2.log"
grep -q '3 case(s): 0 computed, 0 from the result store, 3 reused, 0 failed' "$t/run2.log" && ok || bad "second run recomputed: $(grep 'case(s)' "$t/run2.log")"
# the reused page still plays its frames: linked from the page, and there
if [ $gl = 1 ]; then
  grep -q 'small/frames/frame_000009.png' "$out/small.html" && [ -f "$out/small/frames/frame_000009.png" ] && ok ||
    bad "reused report lost its frames"
fi
# a comment changes the page (the file is shown) but no case: both cases come from the store
echo "# edited" >> "$t/cases/sweep.yaml"
"$bin" run "$t/cases/small.yaml" "$t/cases/sweep.yaml" -o "$out" 2> "$t/run3.log"
grep -q '3 case(s): 0 computed, 2 from the result store, 1 reused, 0 failed' "$t/run3.log" && ok || bad "edited case: $(grep 'case(s)' "$t/run3.log")"

# 5. atomicity: SIGKILL part-way leaves the previous report byte-identical
# (hidden files too); a run that got past the swap before the kill must have
# left a complete report (every page there, every link resolves)
snap() { (cd "$out" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
links_resolve() {
  local page l p
  for page in "$out"/*.html; do
    while IFS= read -r l; do
      [ -z "$l" ] && continue
      p=$(printf '%b' "${l//%/\\x}")
      [ -e "$out/$p" ] || return 1
    done < <(grep -oE '(href|src)="[^"#]+' "$page" | sed -E 's/^(href|src)="//' | grep -vE '^(https?:|mailto:|data:)' | sort -u)
  done
}
snap > "$t/before.txt"
for delay in 0.3 1.0 2.0; do
  "$bin" -q run --force "$t/cases/small.yaml" "$t/cases/sweep.yaml" -o "$out" 2> /dev/null &
  pid=$!
  sleep "$delay"
  kill -KILL "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  rc=$?
  snap > "$t/after.txt"
  if [ $rc = 0 ]; then
    # it finished before the kill: the new report, complete
    links_resolve && [ -f "$out/small.html" ] && [ -f "$out/sweep.html" ] && ok || bad "a finished run's report is incomplete"
    snap > "$t/before.txt"
  elif cmp -s "$t/before.txt" "$t/after.txt"; then
    ok
  elif [ -f "$out/.cartpend-report" ] && links_resolve && [ -f "$out/small.html" ] && [ -f "$out/sweep.html" ]; then
    snap > "$t/before.txt" # killed just after its swap
    ok
  else
    bad "killed after ${delay}s (status $rc): report changed and is not a complete report"
  fi
done

# 6. bad animation input: error naming the cause, exit != 0, report kept
snap > "$t/before.txt"
check_bad() {
  local what=$1 anim=$2 want=$3
  sed "s/^animation: .*/animation: $anim/" "$t/cases/small.yaml" > "$t/cases/bad.yaml"
  "$bin" -q run "$t/cases/bad.yaml" -o "$out" 2> "$t/bad.log"
  local rc=$?
  [ $rc -ne 0 ] && ok || bad "$what: exit status 0"
  grep -q "$want" "$t/bad.log" && ok || bad "$what: message lacks '$want': $(cat "$t/bad.log")"
  snap > "$t/after.txt"
  cmp -s "$t/before.txt" "$t/after.txt" && ok || bad "$what: the previous report changed"
}
check_bad "zero fps" "{fps: 0}" "'fps': must be positive"
check_bad "zero width" "{width: 0}" "'width': must be positive"
check_bad "huge picture" "{width: 100000, height: 100000}" "outside 16..8192 pixels"
check_bad "window outside" "{time_unit: tau, start: 50, end: 500, fps: 1}" "outside"
check_bad "too many frames" "{time_unit: tau, start: 0, end: 60, fps: 1000, max_frames: 100}" "frames"

# 7. the theory document missing: exit 3 naming it, the previous report kept
snap > "$t/before.txt"
CARTPEND_DOCS=/nonexistent "$bin" -q run "$t/cases/small.yaml" -o "$out" 2> "$t/nodoc.log"
rc=$?
[ $rc -eq 3 ] && ok || bad "no theory document: exit status $rc, not 3"
grep -q "theory" "$t/nodoc.log" && ok || bad "no theory document: message lacks it: $(cat "$t/nodoc.log")"
snap > "$t/after.txt"
cmp -s "$t/before.txt" "$t/after.txt" && ok || bad "no theory document: the previous report changed"

# 8. a trace file that cannot be written: exit 3 naming CARTPEND_TRACE before any work, the previous report kept
snap > "$t/before.txt"
CARTPEND_TRACE=/nonexistent/trace.json "$bin" -q run "$t/cases/small.yaml" -o "$out" 2> "$t/notrace.log"
rc=$?
[ $rc -eq 3 ] && ok || bad "unwritable trace: exit status $rc, not 3"
grep -q "CARTPEND_TRACE" "$t/notrace.log" && ok || bad "unwritable trace: message lacks CARTPEND_TRACE: $(cat "$t/notrace.log")"
snap > "$t/after.txt"
cmp -s "$t/before.txt" "$t/after.txt" && ok || bad "unwritable trace: the previous report changed"

# 9. the program id of the cache covers the engine module: a changed module (a
# rebuild of the stages alone) recomputes instead of reusing the old results
eng="$(dirname "$bin")/cartpend-engine.so"
if [ -f "$eng" ]; then
  mkdir -p "$t/bin"
  cp "$bin" "$eng" "$t/bin/"
  printf 'name: probe\nparameters: {mu: 0.05, alpha: 1, K: 1.4}\ntime: {tau_end: 2}\nanalysis: {enabled: false}\nfigures: {enabled: false}\nanimation: {enabled: false}\n' > "$t/probe2.yaml"
  "$t/bin/$(basename "$bin")" -q run "$t/probe2.yaml" -o "$t/eng_out" 2> /dev/null
  "$t/bin/$(basename "$bin")" run "$t/probe2.yaml" -o "$t/eng_out" 2> "$t/eng1.log"
  grep -q '1 case(s): 0 computed, 0 from the result store, 1 reused' "$t/eng1.log" && ok || bad "same module: $(grep 'case(s)' "$t/eng1.log")"
  printf '\0' >> "$t/bin/cartpend-engine.so" # still loads; other bytes
  "$t/bin/$(basename "$bin")" run "$t/probe2.yaml" -o "$t/eng_out" 2> "$t/eng2.log"
  grep -q '1 case(s): 1 computed, 0 from the result store, 0 reused' "$t/eng2.log" && ok || bad "changed module reused old results: $(grep 'case(s)' "$t/eng2.log")"
else
  bad "no engine module beside $bin"
fi

echo "test_pipeline: $pass passed, $fails failed"
[ $fails -eq 0 ]
