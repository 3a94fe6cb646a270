#!/bin/bash
# Interleaved A/B timing of blastsph executables on one case: runs each executable in turn,
# REPS rounds, and prints the fastest and the median solver wall time (summary.json) of each.
# Alternating the runs puts both under the same machine load, which on shared machines varies
# more between minutes than the difference being measured (docs/benchmarks.md).
# usage: tools/ab_bench.sh CASE THREADS REPS EXE_A EXE_B [EXE ...]
set -euo pipefail
case_file=$1 threads=$2 reps=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((i = 0; i < reps; ++i)); do
    k=0
    for exe in "$@"; do
        "$exe" run "$case_file" -o "$work/run$k" -q --threads "$threads"
        /usr/bin/python3 -c "import json,sys; print(sys.argv[1], json.load(open(sys.argv[2]))['wall_time_s'])" \
            "$k" "$work/run$k/summary.json" >> "$work/times"
        k=$((k + 1))
    done
done
k=0
for exe in "$@"; do
    sorted=$(awk -v k="$k" '$1 == k {print $2}' "$work/times" | sort -g)
    n=$(echo "$sorted" | wc -l)
    echo "$exe: fastest $(echo "$sorted" | head -1) s, median $(echo "$sorted" | sed -n "$(((n + 1) / 2))p") s ($n runs, $threads threads)"
    k=$((k + 1))
done
