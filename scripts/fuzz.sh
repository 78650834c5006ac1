#!/usr/bin/env bash
# Runs each libFuzzer harness for a bounded time (README "Hardening").
#   scripts/fuzz.sh BUILD_DIR [HARNESS...]     BUILD_DIR configured with -DMCB_FUZZ=ON (clang)
# FUZZ_SECONDS (default 20) per harness, FUZZ_JOBS (default: nproc) harnesses at a time. Each
# starts from its seed corpus and regressions
# (tests/fuzz/corpus/<h>, tests/fuzz/regressions/<h>); new coverage goes to BUILD_DIR/fuzz-work.
# An input that crashes, leaks, hangs (> FUZZ_TIMEOUT, 60 s: planning may calibrate the rail models, seconds under ASan) or trips a sanitizer is copied into
# tests/fuzz/regressions/<h>/ (commit it: ctest fuzz_regressions_<h> replays it from then on)
# and the script exits 1 after running the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [HARNESS...]}
shift
secs=${FUZZ_SECONDS:-20}
if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  harnesses=()
  for f in "$build"/fuzz/fuzz_*; do harnesses+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi
[ ${#harnesses[@]} -gt 0 ] || { echo "fuzz.sh: no harnesses in $build/fuzz (configure with -DMCB_FUZZ=ON)" >&2; exit 1; }
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One harness: libFuzzer over its corpus for `secs`; its findings become regressions.
fuzz_one() {
  local h=$1 work="$build/fuzz-work/$1"
  mkdir -p "$work/corpus" "$work/artifacts" "tests/fuzz/regressions/$h"
  if ! "$build/fuzz/fuzz_$h" -max_total_time="$secs" -timeout="${FUZZ_TIMEOUT:-60}" -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
        "$work/corpus" "tests/fuzz/corpus/$h" "tests/fuzz/regressions/$h" >"$work/log.txt" 2>&1; then
    echo "== fuzz_$h: FAILED"
    tail -n 60 "$work/log.txt"
    for a in "$work"/artifacts/*; do
      [ -f "$a" ] || continue
      cp "$a" "tests/fuzz/regressions/$h/"
      echo "fuzz.sh: new regression input tests/fuzz/regressions/$h/$(basename "$a")"
    done
    return 1
  fi
  echo "== fuzz_$h: ${secs}s, $(grep -E '^stat::number_of_executed_units' "$work/log.txt" | awk '{print $2}') runs," \
       "peak $(grep -E '^stat::peak_rss_mb' "$work/log.txt" | awk '{print $2}') MB"
}
# FUZZ_JOBS harnesses at a time (default: the number of cores); each is one process.
jobs=${FUZZ_JOBS:-$(nproc)}
failed=()
running=()
for h in "${harnesses[@]}"; do
  fuzz_one "$h" & running+=("$!:$h")
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 0.2; done
done
for r in "${running[@]}"; do
  wait "${r%%:*}" || failed+=("${r#*:}")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]} (inputs copied to tests/fuzz/regressions/; fix, then commit them)" >&2
  exit 1
fi
echo "fuzz.sh: ${#harnesses[@]} harnesses, ${secs}s each, $jobs at a time, no findings"
