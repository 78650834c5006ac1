#!/usr/bin/env bash
# CI's hardening stages, after `make test` (.ci/run; README "Hardening"):
#  1. build/asan (clang, -O1, -DMCB_SANITIZE=address,undefined -DMCB_FUZZ=ON): the unit tests
#     and the service tests under AddressSanitizer + UBSan; then every libFuzzer harness, first
#     over its regressions and seeds, then for FUZZ_SECONDS (scripts/fuzz.sh).
#  2. build/tsan (clang, -O1, -DMCB_SANITIZE=thread): the concurrency tests (the parallel Monte
#     Carlo runner; the service's job queue, HTTP threads and store in process, its workers
#     the ASan build's mcbench) under ThreadSanitizer.
#   scripts/ci-hardening.sh                 all of it
#   scripts/ci-hardening.sh asan-build      only the ASan build (.ci/run starts it at nice 19
#                                           beside `make test`, whose tests leave a core idle)
# The TSan build runs at nice 19 in the background while the ASan tests and the fuzzers run
# (the service tests among them wait on their workers much of the time), and the TSan tests
# wait for it. Only the targets these need are built, unity-built with precompiled headers
# (-DMCB_UNITY=ON -DMCB_PCH=ON, cmake/cold_build.cmake) and line tables only
# (-gline-tables-only: file:line in every sanitizer report); test binaries and fuzzers run JOBS
# at a time (default: the number of cores). Ninja, not make: it starts a target's files before
# the libraries it links are built, which keeps both cores busy through a unity build's few
# large files (make: 1.4 cores). Each stage prints its time; README "Hardening" has the
# measured times.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
configure() {  # DIR SANITIZERS EXTRA...
  local dir=$1 san=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1" -DCMAKE_C_FLAGS="-O1" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DMCB_BUILD_BENCH=OFF -DMCB_PCH=ON -DMCB_UNITY=ON \
    -DMCB_SANITIZE="$san" "${launcher[@]}" "$@" >/dev/null
}
stage() { echo "== ci-hardening: $1 ($(date -u +%T))"; }
# CPU seconds (user + sys) used by this script's finished children so far: on a loaded machine
# the stage's CPU time, halved for the stages that keep both cores busy, estimates its idle wall
# time better than the wall clock does.
cpu_file=$(mktemp)
trap 'rm -f "$cpu_file"' EXIT
cpu() {  # sets CPU; `times` runs in this shell (in $(...) it would count a subshell's children)
  times >"$cpu_file"
  CPU=$(tail -n 1 "$cpu_file" | awk '{ t = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); t += a[1] * 60 + a[2] } printf "%d", t }')
}
# Runs each "BINARY SHARDS FILTER" line of stdin as SHARDS processes (GoogleTest's sharding:
# the binary's tests dealt round-robin), `jobs` processes at a time, each into
# DIR/logs/BINARY.SHARD.log; prints a failing shard's log, and the slowest tests of all. Exit 1 if
# any failed. (A job running in the background, the TSan build, does not count against `jobs`.)
run_tests() {  # DIR
  local dir=$1
  mkdir -p "$dir/logs"
  rm -f "$dir"/logs/*.log "$dir"/logs/*.status
  local failed=0 pids=() names=() bin shards filter i
  while read -r bin shards filter; do
    for ((i = 0; i < shards; i++)); do
      # Each process leaves its exit status in a file: bash's `wait PID` forgets a child reaped
      # while `jobs` runs (it said "not a child of this shell" of a shard that had passed).
      ( GTEST_TOTAL_SHARDS=$shards GTEST_SHARD_INDEX=$i "$dir/tests/$bin" --gtest_filter="$filter" \
          >"$dir/logs/$bin.$i.log" 2>&1
        echo $? >"$dir/logs/$bin.$i.status" ) & pids+=("$!") names+=("$bin.$i")
      while [ "$(jobs -rp | grep -cvx "${tsan_pid:-none}")" -ge "$jobs" ]; do sleep 0.2; done
    done
  done
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" 2>/dev/null || true
    if [ "$(cat "$dir/logs/${names[$i]}.status" 2>/dev/null)" = 0 ]; then
      echo "-- ${names[$i]}: $(grep -E '^\[  PASSED  \]' "$dir/logs/${names[$i]}.log")"
    else
      failed=1
      echo "-- ${names[$i]}: FAILED"
      grep -vE '^\[ +(RUN|OK) +\]' "$dir/logs/${names[$i]}.log" | tail -n 80
    fi
  done
  echo "slowest tests:"
  cat "$dir"/logs/*.log | grep -E '^\[       OK \] .* \([0-9]+ ms\)$' |
    sed -E 's/^\[       OK \] (.*) \(([0-9]+) ms\)$/\2 \1/' | sort -rn | head -n 8 | sed 's/^/   /' || true
  return $failed
}
# The unit-test executables (all but the plugin and SDK ones, which load or build code outside
# these flags, and the particle-filter ones, slow under ASan) and the service tests over real
# HTTP. The fuzz regressions need no replay binary here: each libFuzzer binary runs its
# regressions and seeds first (scripts/fuzz.sh), under the same sanitizers.
asan_tests=(mcb_core_tests mcb_runner_tests mcb_rail_tests mcb_planar_data_tests mcb_gate_tests
            mcb_server_tests mcb_server_integration_tests)
fuzz_targets=()
for h in spec_planning rail_csv planar_csv beacon_map map_yaml_pgm models_file result_reader http_router; do
  fuzz_targets+=("fuzz_$h")
done
asan_build() {
  configure build/asan address,undefined -DMCB_FUZZ=ON
  cmake --build build/asan -j "$jobs" --target mcbench "${asan_tests[@]}" "${fuzz_targets[@]}"
}
# The service's concurrency runs inside the test binary (InProcessServer); its jobs' workers are
# the ASan build's mcbench (the runner's threads are checked in-process by the runner tests), so
# the command-line program is not built a third time. That binary comes from the same compiler
# at the same -O1 as this stage's in-process reference results, and sanitizers change no
# floating-point operation (-ffp-contract=off), so ServeJobs still compares like with like.
tsan_build() {
  configure build/tsan thread -DMCB_TEST_MCBENCH="$PWD/build/asan/mcbench"
  cmake --build build/tsan -j "$jobs" --target mcb_runner_e2e_tests mcb_server_integration_tests
}
if [ "${1:-}" = asan-build ]; then
  asan_build
  exit 0
fi
[ $# -eq 0 ] || { echo "usage: scripts/ci-hardening.sh [asan-build]" >&2; exit 2; }

cpu; t0=$(date +%s) c0=$CPU
stage "ASan+UBSan build"
asan_build
cpu; t1=$(date +%s) c1=$CPU
stage "TSan build, in the background at nice 19"
mkdir -p build/tsan
rm -f build/tsan/build.status
( renice -n 19 -p "$BASHPID" >/dev/null; tsan_build >build/tsan/build.log 2>&1; echo $? >build/tsan/build.status ) &
tsan_pid=$!
trap 'kill "$tsan_pid" 2>/dev/null || true; rm -f "$cpu_file"' EXIT
stage "ASan+UBSan tests"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Three service tests cannot hold under ASan, by what they test, and run in `make test` only:
# RLIMIT_AS on a worker (ASan reserves terabytes of shadow address space), a plugin's deliberate
# SIGSEGV (ASan reports it and exits instead of dying by the signal the test expects), and a
# 32-client burst whose client timeouts assume optimised code.
asan_skip='-WorkerLimits.MemoryLimit*:Signals/WorkerKilled.*SIGSEGV*:ServeJobs.BurstOfConcurrent*'
# The slowest binaries first and in shards (under ASan, at load 8: the service tests 167 s in
# all, the rail tests 112 s with one of 79 s, the planar data tests 81 s, the runner 28 s), so
# that the two cores stay busy to the end and the last process to start is a short one.
printf '%s\n' "mcb_server_integration_tests 3" "mcb_rail_tests 2" "mcb_planar_data_tests 2" \
    "mcb_runner_tests 1" "mcb_gate_tests 1" "mcb_core_tests 1" "mcb_server_tests 1" |
  sed "s|\$| $asan_skip|" | run_tests build/asan
cpu; t2=$(date +%s) c2=$CPU
stage "fuzzing"
FUZZ_JOBS=$jobs scripts/fuzz.sh build/asan
cpu; t3=$(date +%s) c3=$CPU
stage "waiting for the TSan build"
wait "$tsan_pid" 2>/dev/null || true  # (its status is in the file, as run_tests does it)
while kill -0 "$tsan_pid" 2>/dev/null; do sleep 1; done
if [ "$(cat build/tsan/build.status 2>/dev/null)" != 0 ]; then
  tail -n 80 build/tsan/build.log
  echo "ci-hardening: the TSan build failed (build/tsan/build.log)" >&2
  exit 1
fi
cpu; t4=$(date +%s) c4=$CPU
stage "TSan tests"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp"
printf '%s\n' \
  "mcb_server_integration_tests 1 ServeJobs.*" \
  "mcb_runner_e2e_tests 1 MonteCarloRunner.SameSeed*:MonteCarloRunner.ParticleFilterIsDeterministic*:MonteCarloRunner.Cancel*" |
  run_tests build/tsan
cpu; t5=$(date +%s) c5=$CPU
# The TSan build ran beside the ASan tests and the fuzzers; its CPU time counts when it is
# reaped, in "waiting for the tsan build".
echo "ci-hardening (wall s / CPU s): asan build $((t1 - t0))/$((c1 - c0)), asan tests $((t2 - t1))/$((c2 - c1))," \
     "fuzz $((t3 - t2))/$((c3 - c2)), waiting for the tsan build $((t4 - t3))/$((c4 - c3))," \
     "tsan tests $((t5 - t4))/$((c5 - c4)); total $((t5 - t0))/$((c5 - c0))"
