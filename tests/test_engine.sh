#!/usr/bin/env bash
# test_engine.sh CARTPEND SOURCE_DIR BUILD_DIR: the front end and the engine
# module (src/engine.h):
#  - the executable needs no engine library at load time (only libc, libm,
#    libyaml, libnettle; a sanitizer's runtime), the module exports one symbol;
#  - a copy of the executable without its module still runs --version, keys
#    and check; a computing command stops with exit 1, naming the paths it
#    looked at, and writes nothing; a broken module: exit 1, its path and
#    dlerror()'s reason;
#  - an installed tree (cmake --install) finds its module in lib/cartpend/
#    from any working directory and writes the build tree's trajectory.csv.
set -uo pipefail
bin=$1 src=$2 build=$3
t=$(mktemp -d /tmp/cp_engine.XXXXXX)
trap 'rm -rf "$t"' EXIT
fails=0 pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
mod=$(dirname "$bin")/cartpend-engine.so
case_file=$src/cases/paper/fig02.yaml

# load-time libraries of the executable; exported symbols of the module
needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | grep -Ev '^lib(c|m|yaml-0|nettle|dl|asan|ubsan|stdc\+\+|gcc_s|pthread|rt)\.so' | tr '\n' ' ')
[ -z "$needed" ] && ok || bad "the executable links engine libraries at load time: $needed"
readelf -d "$mod" | grep -q 'NEEDED.*libcairo' && ok || bad "$mod: no libcairo among its libraries (is it the engine?)"
exported=$(nm -D --defined-only "$mod" | awk '{print $3}' | grep -Ev '^(_init|_fini|__bss_start|_edata|_end|__odr_asan\..*)$' | tr '\n' ' ')
[ "$exported" = "cp_engine_v1 " ] && ok || bad "the module exports '$exported', not only cp_engine_v1"

# the executable alone: the front end works, the engine is missed clearly
mkdir -p "$t/alone" "$t/wd"
cp "$bin" "$t/alone/cartpend"
# (into files: grep -q would end the pipe before the program)
"$t/alone/cartpend" --version > "$t/version.out" && grep -q '^cartpend ' "$t/version.out" && ok || bad "--version without the module"
"$t/alone/cartpend" keys > "$t/keys.out" && grep -q 'omega1' "$t/keys.out" && ok || bad "keys without the module"
"$t/alone/cartpend" check "$case_file" 2> "$t/check.err" && ok || bad "check without the module: $(cat "$t/check.err")"
printf 'name: bad\nparameters: {omgea1: 2}\n' > "$t/bad.yaml"
"$t/alone/cartpend" check "$t/bad.yaml" 2> "$t/bad.err"
rc=$?
[ $rc -eq 2 ] && grep -q 'bad.yaml:2:.*omgea1' "$t/bad.err" && ok || bad "check of a bad file without the module: exit $rc, $(cat "$t/bad.err")"
(cd "$t/wd" && "$t/alone/cartpend" simulate -o "$t/o-alone" "$case_file" 2> "$t/alone.err")
rc=$?
[ $rc -eq 1 ] && ok || bad "simulate without the module: exit $rc, expected 1"
grep -q "engine module not found: neither $t/alone/cartpend-engine.so nor $t/alone/.*cartpend-engine.so exists" "$t/alone.err" &&
  ok || bad "simulate without the module: message '$(cat "$t/alone.err")'"
[ ! -e "$t/o-alone" ] && ok || bad "simulate without the module wrote $t/o-alone"
echo 'not an ELF file' > "$t/alone/cartpend-engine.so"
(cd "$t/wd" && "$t/alone/cartpend" run -o "$t/o-alone" "$case_file" 2> "$t/broken.err")
rc=$?
[ $rc -eq 1 ] && grep -q "engine module $t/alone/cartpend-engine.so: .*\(invalid ELF header\|file too short\)" "$t/broken.err" &&
  ok || bad "a broken module: exit $rc, message '$(cat "$t/broken.err")'"
[ ! -e "$t/o-alone" ] && ok || bad "run with a broken module wrote $t/o-alone"

# an installed tree, run from elsewhere: the same trajectory as the build tree's program
if cmake --install "$build" --prefix "$t/prefix" > "$t/install.log" 2>&1; then
  ok
  [ -f "$t/prefix/lib/cartpend/cartpend-engine.so" ] || [ -n "$(find "$t/prefix" -name cartpend-engine.so)" ] &&
    ok || bad "install: no cartpend-engine.so under $t/prefix"
  (cd "$t/wd" && "$t/prefix/bin/cartpend" -q simulate -o "$t/o-inst" "$case_file") && ok || bad "installed simulate failed"
  (cd "$t/wd" && "$bin" -q simulate -o "$t/o-build" "$case_file") && ok || bad "build-tree simulate failed"
  for f in $(cd "$t/o-build" && find . -name trajectory.csv); do
    cmp -s "$t/o-build/$f" "$t/o-inst/$f" && ok || bad "installed program's $f differs from the build tree's"
  done
else
  bad "cmake --install failed: $(tail -3 "$t/install.log")"
fi

echo "test_engine: $pass passed, $fails failed"
[ $fails -eq 0 ]
