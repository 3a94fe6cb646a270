#!/bin/bash
# Interleaved A/B timing like tools/ab_bench.sh, with each round classified by the speed of each
# vCPU: a short case pinned to CPU 0 and to CPU 1 on one thread (taskset), then every executable
# once on 2 threads. One row per round: time, round, probe wall on CPU 0 and CPU 1 (s), then each
# executable's solver wall time (s, summary.json). On the project's 2-vCPU machines one vCPU runs
# 40-45% slower for seconds to minutes at a time (docs/benchmarks.md, 2026-12-20 afternoon);
# rounds whose probes differ by more than 10% are those phases.
# usage: tools/ab_bench_probed.sh CASE PROBE_CASE ROUNDS EXE_A EXE_B [EXE ...]
set -euo pipefail
case_file=$1 probe_case=$2 rounds=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wall() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$1/summary.json"; }
for ((i = 0; i < rounds; ++i)); do
    row="$(date +%H:%M:%S) $i"
    for cpu in 0 1; do
        taskset -c "$cpu" "$1" run "$probe_case" -o "$work/probe$cpu" -q --threads 1
        row="$row $(wall "$work/probe$cpu")"
    done
    k=0
    for exe in "$@"; do
        "$exe" run "$case_file" -o "$work/run$k" -q --threads 2
        row="$row $(wall "$work/run$k")"
        k=$((k + 1))
    done
    echo "$row"
done
