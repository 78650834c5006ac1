#!/usr/bin/env bash
# CI's hardening stages, after `make test` (.ci/run; README "Hardening"):
#  1. build/asan (clang, -O1, -DMCB_SANITIZE=address,undefined -DMCB_FUZZ=ON): the unit tests
#     and the service tests under AddressSanitizer + UBSan; then every libFuzzer harness, first
#     over its regressions and seeds, then for FUZZ_SECONDS (scripts/fuzz.sh).
#  2. build/tsan (clang, -O1, -DMCB_SANITIZE=thread): the concurrency tests (the parallel Monte
#     Carlo runner, the job queue and its workers) under ThreadSanitizer.
# Only the targets these need are built. Each stage prints its time.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
configure() {  # DIR SANITIZERS EXTRA...
  local dir=$1 san=$2
  shift 2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g" -DCMAKE_C_FLAGS="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DMCB_BUILD_BENCH=OFF \
    -DMCB_SANITIZE="$san" "${launcher[@]}" "$@" >/dev/null
}
stage() { echo "== ci-hardening: $1 ($(date -u +%T))"; }
t0=$(date +%s)

stage "ASan+UBSan build"
configure build/asan address,undefined -DMCB_FUZZ=ON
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
cmake --build build/asan -j "$jobs" --target mcbench "${asan_tests[@]}" "${fuzz_targets[@]}"
t1=$(date +%s)
stage "ASan+UBSan tests"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Three service tests cannot hold under ASan, by what they test, and run in `make test` only:
# RLIMIT_AS on a worker (ASan reserves terabytes of shadow address space), a plugin's deliberate
# SIGSEGV (ASan reports it and exits instead of dying by the signal the test expects), and a
# 32-client burst whose client timeouts assume optimised code.
asan_skip='-WorkerLimits.MemoryLimit*:Signals/WorkerKilled.*SIGSEGV*:ServeJobs.BurstOfConcurrent*'
for t in "${asan_tests[@]}"; do
  echo "-- $t"
  "build/asan/tests/$t" --gtest_brief=1 --gtest_filter="$asan_skip"
done
t2=$(date +%s)
stage "fuzzing"
scripts/fuzz.sh build/asan
t3=$(date +%s)

stage "TSan build"
configure build/tsan thread
cmake --build build/tsan -j "$jobs" --target mcbench mcb_runner_e2e_tests mcb_server_integration_tests
t4=$(date +%s)
stage "TSan tests"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp"
build/tsan/tests/mcb_runner_e2e_tests --gtest_brief=1 \
  --gtest_filter='MonteCarloRunner.SameSeed*:MonteCarloRunner.ParticleFilterIsDeterministic*:MonteCarloRunner.Cancel*'
build/tsan/tests/mcb_server_integration_tests --gtest_brief=1 --gtest_filter='ServeJobs.*'
t5=$(date +%s)
echo "ci-hardening: asan build $((t1 - t0))s, asan tests $((t2 - t1))s, fuzz $((t3 - t2))s," \
     "tsan build $((t4 - t3))s, tsan tests $((t5 - t4))s; total $((t5 - t0))s"
