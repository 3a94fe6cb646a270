#!/bin/bash
# Distributed runs (docs/design.md "Several machines") against one-process runs of the same case:
# every file they write must be identical, byte for byte, but summary.json's timings and process
# and thread counts. Checkpoints hold the whole particle state (rates included), so identical
# checkpoints mean bitwise-identical states.
#   verify_mpi.sh BLASTSPH MPIEXEC SOURCE_DIR
# Cases: the small 2D slab (one gas pair loop) with 2 and 3 processes, the small rock blast (two
# passes, the gas-rock interface, damage) with the gradient correction with 2 processes of 1 and
# of 2 threads, a restart of a distributed run from its checkpoint, a blow-up, and an error of
# the root's alone (its output folder cannot be made).
set -u
exe=$1 mpiexec=$2 src=$3
work=$(mktemp -d /tmp/blastsph_mpi.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail=0
launch=("$mpiexec")
# Open MPI's: as root in CI containers (its launcher refuses root otherwise, even for --version),
# and more processes than cores on a 2-core machine; other MPIs ignore these variables
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
if "$mpiexec" --version 2>&1 | grep -q "Open MPI\|OpenRTE"; then launch+=(--bind-to none); fi

# same DIR_A DIR_B LABEL: every file but summary.json identical; summary.json identical but its
# timing, thread and process lines
same() {
  local a=$1 b=$2 label=$3
  if ! diff -rq -x summary.json -x .blastsph.lock "$a" "$b"; then
    echo "FAIL $label: the outputs differ"; fail=1; return
  fi
  if ! diff <(grep -vE '"(threads|processes|wall_time_s|exchange_wall_time_s|particle_steps_per_s|pair_interactions_per_s)"' "$a/summary.json") \
            <(grep -vE '"(threads|processes|wall_time_s|exchange_wall_time_s|particle_steps_per_s|pair_interactions_per_s)"' "$b/summary.json"); then
    echo "FAIL $label: summary.json differs"; fail=1; return
  fi
  local n; n=$(find "$a" -type f | wc -l)
  echo "ok   $label: $n files identical"
}
run1() { OMP_NUM_THREADS=1 "$exe" run "$@" -q --threads 1; }
# A broken build could leave processes waiting for each other for ever (the time-step check is
# meant to stop that): the launcher, and with it its processes, goes after 5 minutes.
runN() { local np=$1; shift; timeout -k 10 300 "${launch[@]}" -np "$np" "$exe" run "$@" -q --threads "${THREADS:-1}"; }

slab=$src/cases/tnt_slab_2d_small.toml
run1 "$slab" -o "$work/slab1" --checkpoint-every 2e-6 || { echo "FAIL: one-process slab run"; exit 1; }
for np in 2 3; do
  runN "$np" "$slab" -o "$work/slab$np" --checkpoint-every 2e-6 || { echo "FAIL: slab with $np processes, exit $?"; fail=1; continue; }
  grep -q "\"processes\": $np" "$work/slab$np/summary.json" || { echo "FAIL: summary.json does not say $np processes"; fail=1; }
  same "$work/slab1" "$work/slab$np" "2D slab, $np processes"
done

# the rock blast with the gradient correction: its [numerics] table gets the key
rock=$work/rock.toml
sed "s#\"data/#\"$src/data/#" "$src/cases/rock_blast_2d_small.toml" > "$rock"
if grep -q '^\[numerics\]' "$rock"; then sed -i 's/^\[numerics\]/[numerics]\ngradient_correction = true/' "$rock"
else printf '\n[numerics]\ngradient_correction = true\n' >> "$rock"; fi
run1 "$rock" -o "$work/rock1" --checkpoint-every 1e-5 || { echo "FAIL: one-process rock run"; exit 1; }
runN 2 "$rock" -o "$work/rock2" --checkpoint-every 1e-5 || { echo "FAIL: rock with 2 processes, exit $?"; fail=1; }
same "$work/rock1" "$work/rock2" "rock blast with the gradient correction, 2 processes"

# processes with threads of their own (the threads' and the ranks' shares together)
THREADS=2 runN 2 "$rock" -o "$work/rock2x2" --checkpoint-every 1e-5 || { echo "FAIL: rock with 2 processes x 2 threads, exit $?"; fail=1; }
same "$work/rock1" "$work/rock2x2" "rock blast with the gradient correction, 2 processes x 2 threads"

# a distributed restart from the first checkpoint continues as the uninterrupted run
first=$(ls "$work/rock2/checkpoints/"*.bsph | head -1)
runN 2 "$rock" -o "$work/rock_restart" --checkpoint-every 1e-5 --restart "$first" ||
  { echo "FAIL: distributed restart, exit $?"; fail=1; }
compared=0
for f in $(cd "$work/rock_restart/snapshots" && ls snap_*.vtu); do  # those written after the checkpoint
  cmp -s "$work/rock1/snapshots/$f" "$work/rock_restart/snapshots/$f" || { echo "FAIL restart: $f differs"; fail=1; }
  compared=$((compared + 1))
done
if [ $compared -eq 0 ]; then echo "FAIL restart: no snapshot written after the checkpoint"; fail=1
else echo "ok   restart of a distributed run from $(basename "$first"): $compared snapshots identical"; fi

# a blow-up (a velocity limit the detonation passes at step 9) stops every process with status 3,
# and rank 0 writes the same last state as one process
blow=$work/blowup.toml
sed "s#\"data/#\"$src/data/#" "$slab" > "$blow"
printf '\n[numerics]\nmax_velocity = 500.0\n' >> "$blow"
run1 "$blow" -o "$work/blow1" 2>/dev/null; s1=$?
runN 2 "$blow" -o "$work/blow2" >/dev/null 2>&1; s2=$?
if [ $s1 -ne 3 ] || [ $s2 -ne 3 ]; then echo "FAIL blow-up: exit $s1 (one process), $s2 (two), expected 3"; fail=1
else same "$work/blow1" "$work/blow2" "a blow-up with 2 processes (exit 3, its last state)"; fi

# an error of the root's alone stops every process, with its message and exit status 1
touch "$work/not_a_folder"
out=$(runN 2 "$slab" -o "$work/not_a_folder/run" 2>&1); status=$?
if [ $status -eq 0 ] || ! grep -q "blastsph: error:" <<<"$out"; then
  echo "FAIL: an unusable output folder under $mpiexec: exit $status, output: $out"; fail=1
else
  echo "ok   an unusable output folder: exit $status, 'blastsph: error:' printed"
fi
exit $fail
