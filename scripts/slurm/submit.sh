#!/usr/bin/env bash
# Submits `pi2grasp reproduce NAME... [options]` to Slurm: the learning sessions as a job array (one session
# per task, --cpus-per-task = --threads), then the final `reproduce` as a job that starts once every task has
# succeeded (--dependency=afterok). Prints the two job ids.
#
#   scripts/slurm/submit.sh [--threads T] NAME... [--quick] [--seeds 1,2,3] [--out DIR] [--experiments DIR]
#
# PI2GRASP names the binary (default: `pi2grasp` on PATH, else target/release/pi2grasp of this checkout);
# every node must see it and the output folder at the same paths (a shared file system). The jobs file is
# written beside the output folder as OUT/jobs-<date>.txt; Slurm's logs go to OUT/slurm-logs/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
threads=1
args=()
out="results"
while [ $# -gt 0 ]; do
  case "$1" in
    --threads) threads="${2:?--threads needs a value}"; shift 2 ;;
    --threads=*) threads="${1#--threads=}"; shift ;;
    --out) out="${2:?--out needs a value}"; args+=("$1" "$2"); shift 2 ;;
    --emit-jobs*) echo "submit.sh: --emit-jobs is set by this script" >&2; exit 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
[ ${#args[@]} -gt 0 ] || { sed -n '2,11p' "$0" >&2; exit 2; }
bin="${PI2GRASP:-}"
if [ -z "$bin" ]; then
  bin="$(command -v pi2grasp || true)"
  [ -n "$bin" ] || bin="$here/../../target/release/pi2grasp"
fi
[ -x "$bin" ] || { echo "submit.sh: no pi2grasp binary at $bin (set PI2GRASP)" >&2; exit 1; }
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
mkdir -p "$out/slurm-logs"
out="$(cd "$out" && pwd)"
jobs_file="$out/jobs-$(date +%Y%m%d-%H%M%S).txt"
"$bin" reproduce "${args[@]}" --threads "$threads" --emit-jobs "$jobs_file"
n="$(wc -l < "$jobs_file")"
dependency=()
if [ "$n" -gt 0 ]; then
  array="$(sbatch --parsable --array="0-$((n - 1))" --cpus-per-task="$threads" \
    -o "$out/slurm-logs/session_%A_%a.out" "$here/reproduce.sbatch" "$jobs_file")"
  dependency=(--dependency="afterok:$array")
  echo "array job $array: $n learning session(s) from $jobs_file"
else
  echo "no learning session left to run"
fi
final="$(sbatch --parsable "${dependency[@]}" --cpus-per-task="$threads" \
  -o "$out/slurm-logs/reproduce_%j.out" "$here/reproduce.sbatch" "$bin" reproduce "${args[@]}" --threads "$threads")"
echo "final job $final: pi2grasp reproduce ${args[*]} --threads $threads"
