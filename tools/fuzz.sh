#!/bin/bash
# Builds the libFuzzer targets (tests/fuzz) with clang-14 + ASan + UBSan in build-fuzz and runs
# each for N seconds (default 30):  tools/fuzz.sh [N]
#   fuzz_case_reader  readCase on mutated TOML, seeded with cases/*.toml
#   fuzz_checkpoint   readCheckpoint<2> on mutated files, seeded with valid checkpoints that the
#                     fuzzer itself writes (BLASTSPH_FUZZ_SEED_DIR)
# Exits non-zero if either fuzzer reports a finding (crash, sanitizer error, leak, timeout,
# out-of-memory); the reproducer is left in build-fuzz/artifacts/. Reproduce one with
#   build-fuzz/tests/fuzz/fuzz_checkpoint build-fuzz/artifacts/fuzz_checkpoint-crash-<hash>
# Environment: BLASTSPH_FUZZ_BUILD (build dir), JOBS (build parallelism).
set -euo pipefail

SECS="${1:-30}"
case "$SECS" in '' | *[!0-9]*) echo "usage: $0 [seconds per fuzzer]" >&2; exit 2 ;; esac
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${BLASTSPH_FUZZ_BUILD:-$ROOT/build-fuzz}"
JOBS="${JOBS:-$(nproc)}"

# --- toolchain: clang-14, its runtime (libFuzzer, sanitizers) and OpenMP for clang ----------
MISSING=""
for p in clang-14 libclang-rt-14-dev libomp-14-dev; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    MISSING="$MISSING $p"
  fi
done
if [ -n "$MISSING" ]; then
  echo "fuzz.sh: installing$MISSING"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $MISSING
fi

# --- configure and build -------------------------------------------------------------------
if ! grep -Eq 'add_subdirectory\(\s*tests/fuzz\s*\)' "$ROOT/CMakeLists.txt"; then
  echo "fuzz.sh: CMakeLists.txt must contain: if(BLASTSPH_FUZZ) add_subdirectory(tests/fuzz) endif()" >&2
  exit 2
fi
CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$BUILD" \
  -DCMAKE_BUILD_TYPE=Debug -DBLASTSPH_FUZZ=ON -DBLASTSPH_TESTS=OFF -DBLASTSPH_BENCH=OFF >/dev/null
cmake --build "$BUILD" --target fuzz_case_reader fuzz_checkpoint -j "$JOBS"
BIN="$BUILD/tests/fuzz"

# --- corpora -------------------------------------------------------------------------------
# Seeds are read-only inputs; the fuzzers add what they find to corpus/<name> (kept between runs).
SEEDS="$BUILD/seeds"
mkdir -p "$SEEDS/case_reader" "$SEEDS/checkpoint" "$BUILD/corpus/case_reader" \
  "$BUILD/corpus/checkpoint" "$BUILD/artifacts" "$BUILD/logs"
for f in "$ROOT"/cases/*.toml "$ROOT"/tests/verification/cases/*.toml; do
  [ -f "$f" ] && cp "$f" "$SEEDS/case_reader/"
done

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# The fuzzers' scratch files (a case file, a checkpoint) go to a temporary folder of their own,
# removed on exit.
SCRATCH="$(mktemp -d "${TMPDIR:-/tmp}/blastsph_fuzz.XXXXXX")"
trap 'rm -rf "$SCRATCH"' EXIT

STATUS=0
run() {  # run <fuzzer> <corpus name>
  local name="$1" corpus="$2" rc=0
  echo "fuzz.sh: running $name for ${SECS}s (log: $BUILD/logs/$name.log)"
  TMPDIR="$SCRATCH" "$BIN/$name" -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$BUILD/artifacts/$name-" \
    "$BUILD/corpus/$corpus" "$SEEDS/$corpus" >"$BUILD/logs/$name.log" 2>&1 || rc=$?
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$BUILD/logs/$name.log" || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $name FOUND A PROBLEM (exit $rc):"
    grep -E 'ERROR|runtime error|SUMMARY|Test unit written|threw a non' "$BUILD/logs/$name.log" | head -20 || true
    STATUS=1
  else
    echo "fuzz.sh: $name: no findings"
  fi
}
run fuzz_case_reader case_reader
BLASTSPH_FUZZ_SEED_DIR="$SEEDS/checkpoint" run fuzz_checkpoint checkpoint
exit "$STATUS"
