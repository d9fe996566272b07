#!/usr/bin/env bash
# compare_reports.sh A B: exit 0 when the report folders A and B hold the
# same files with the same bytes, apart from what is allowed to differ
# between runs: the timing fields ("seconds" in the JSON files, the timing
# tables and wall time of the pages), the date, result.bin (which carries
# the same timings in binary) and the cache manifests .cache (checksums of
# files that hold timings).  Prints the differences otherwise.
set -uo pipefail
a=$1 b=$2
norm() {
  sed -E -e 's/"seconds": [-+0-9.eE]+/"seconds": T/g' \
    -e 's#<td>[0-9.]+ s</td>#<td>T</td>#g' \
    -e 's#<span class="stat-num">[0-9.]+ s</span>#<span class="stat-num">T</span>#g' \
    -e 's#<dt>date</dt><dd>[^<]*</dd>#<dt>date</dt><dd>D</dd>#g' "$1"
}
list() { (cd "$1" && find . -type f ! -name result.bin ! -name .cache | LC_ALL=C sort); }
rc=0
if ! diff <(list "$a") <(list "$b") >/dev/null; then
  echo "compare: the file lists differ:"; diff <(list "$a") <(list "$b") | head -20; rc=1
fi
while IFS= read -r f; do
  [ -f "$b/$f" ] || continue
  if cmp -s "$a/$f" "$b/$f"; then continue; fi
  case "$f" in
    *.json|*.html) diff <(norm "$a/$f") <(norm "$b/$f") >/dev/null && continue ;;
  esac
  echo "compare: $f differs"; rc=1
done < <(list "$a")
n=$(list "$a" | wc -l)
[ "$n" -gt 0 ] || { echo "compare: $a is empty"; rc=1; }
[ $rc -eq 0 ] && echo "compare: $n files equal (timings and dates aside)"
exit $rc
