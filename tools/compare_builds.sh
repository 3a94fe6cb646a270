#!/bin/bash
# Runs the shipped small cases with two blastsph executables (built by different compilers, say)
# and compares their output folders file by file, summary.json (wall times) aside. Exits 1 if
# any file differs: the arithmetic of the two builds is then not the same (docs/design.md,
# "Compilers"). Both executables must come from one source tree: used_parameters.toml records the
# path of each material's data file, which each executable looks up in the tree it was built from.
# usage: tools/compare_builds.sh EXE_A EXE_B
set -euo pipefail
a=$1 b=$2
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for c in tnt_slab_2d_small rock_blast_2d_small bench_3d sod; do
    "$a" run "$here/cases/$c.toml" -o "$work/a_$c" -q --threads 2
    "$b" run "$here/cases/$c.toml" -o "$work/b_$c" -q --threads 2
    n=$(cd "$work/a_$c" && find . -type f ! -name summary.json ! -name .blastsph.lock | wc -l)
    if diff -rq -x summary.json "$work/a_$c" "$work/b_$c"; then
        echo "$c: $n files, identical"
    else
        echo "$c: the two builds differ"
        status=1
    fi
done
exit $status
