#!/usr/bin/env bash
# Submit a cartpend run to Slurm as N shards (a job array) and the report
# job that waits for all of them (--dependency=afterok):
#
#   scripts/slurm/submit.sh -n 16 -o /shared/out cases/examples/study.yaml
#   squeue -u $USER                        # watch; then open /shared/out/index.html
#
# The case files are copied to OUT.slurm/cases/ beside OUT, with the job
# logs in OUT.slurm/logs/, so the nodes need to share only the folder that
# holds OUT and OUT.slurm; cartpend must be installed on every node (or
# give its path with -c, on the shared folder).  Options after `--` go to
# both sbatch calls (e.g. -p partition, -A account, --cpus-per-task=8).
# Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage() { echo "usage: $0 -n SHARDS -o OUT [-c CARTPEND] [-f 'cartpend flags'] CASE.yaml... [-- sbatch options]" >&2; exit 2; }
n= out= cartpend=${CARTPEND:-cartpend} flags=
while getopts "n:o:c:f:h" opt; do
  case $opt in
    n) n=$OPTARG ;; o) out=$OPTARG ;; c) cartpend=$OPTARG ;; f) flags=$OPTARG ;; *) usage ;;
  esac
done
shift $((OPTIND - 1))
cases=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do cases+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[[ "$n" =~ ^[1-9][0-9]*$ ]] && [ -n "$out" ] && [ ${#cases[@]} -gt 0 ] || usage
command -v sbatch >/dev/null || { echo "submit: sbatch not found (is this a Slurm login node?)" >&2; exit 1; }
out=$(mkdir -p "$(dirname "$out")" && cd "$(dirname "$out")" && pwd)/$(basename "$out")
work="$out.slurm"
mkdir -p "$work/cases" "$work/logs"
# the cases where every node sees them; a name used twice would be ambiguous
copies=()
for c in "${cases[@]}"; do
  b=$(basename "$c")
  for p in "${copies[@]}"; do [ "$(basename "$p")" != "$b" ] || { echo "submit: two case files named $b" >&2; exit 2; }; done
  cp "$c" "$work/cases/$b.tmp.$$" && mv "$work/cases/$b.tmp.$$" "$work/cases/$b"
  copies+=("$work/cases/$b")
done
# validate before queueing anything: a bad case file fails here, not on a node
"$cartpend" check -q "${copies[@]}"
export CARTPEND="$cartpend" CARTPEND_OUT="$out" CARTPEND_FLAGS="$flags"
array=$(sbatch --parsable --export=ALL --array=1-"$n" -o "$work/logs/shard_%a.txt" "$@" \
  "$here/shard.sbatch" "${copies[@]}")
array=${array%%;*}
report=$(sbatch --parsable --export=ALL --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
  -o "$work/logs/report.txt" "$@" "$here/report.sbatch" "${copies[@]}")
report=${report%%;*}
echo "$array $report"
