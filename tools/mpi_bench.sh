#!/bin/bash
# Threads against processes (docs/benchmarks.md "Several processes"): interleaved rounds of one
# process with 1 thread, one process with 2 threads and 2 MPI processes with 1 thread each, on a
# copy of CASE shortened to END_TIME seconds with VTU off (tools/bench.py's copy). Prints each
# run's wall time, particle-steps/s and, for the processes, the first one's exchange time; then the
# fastest of each kind. The shortest time of several is the machine's least disturbed.
#   tools/mpi_bench.sh [CASE] [ROUNDS] [END_TIME] [EXE]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
case=${1:-$root/cases/tnt_slab_2d.toml} rounds=${2:-5} end=${3:-2e-6} exe=${4:-$root/build/blastsph}
py=/usr/bin/python3
work=$(mktemp -d /tmp/mpi_bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
$py -c "import sys; sys.path.insert(0, '$root/tools'); import bench, pathlib; \
bench.make_case_copy(pathlib.Path('$case'), $end, pathlib.Path('$work/case.toml'))"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # Open MPI as root (CI containers)
launch=(mpiexec)
if mpiexec --version 2>&1 | grep -q "Open MPI\|OpenRTE"; then launch+=(--bind-to none); fi
for r in $(seq "$rounds"); do
  for cfg in "1 1" "1 2" "2 1"; do
    set -- $cfg
    d=$work/run_$1_$2; rm -rf "$d"
    if [ "$1" = 1 ]; then "$exe" run "$work/case.toml" -o "$d" -q --threads "$2"
    else "${launch[@]}" -np "$1" "$exe" run "$work/case.toml" -o "$d" -q --threads "$2"; fi
    $py - "$d/summary.json" "$r" "$1" "$2" >> "$work/rows" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(sys.argv[2], sys.argv[3], sys.argv[4], s["wall_time_s"], s["particle_steps_per_s"], s["steps"],
      s.get("exchange_wall_time_s", 0.0))
PY
    tail -1 "$work/rows" | awk '{printf "round %s: %s process(es) x %s thread(s): %.2f s, %.3g particle-steps/s, %d steps, exchange %.2f s\n", $1, $2, $3, $4, $5, $6, $7}'
  done
done
awk '{k=$2"x"$3; if (!(k in best) || $4 < best[k]) {best[k]=$4; ex[k]=$7}}
     END {printf "fastest: 1x1 %.2f s, 1x2 %.2f s (%.2fx), 2x1 %.2f s (%.2fx, exchange %.2f s)\n",
          best["1x1"], best["1x2"], best["1x1"]/best["1x2"], best["2x1"], best["1x1"]/best["2x1"], ex["2x1"]}' "$work/rows"
