#!/usr/bin/env bash
# The end of `make bench`: in one run, mcbench against the numpy peer at N = 100, 1000 and 10^4
# (bench/compare_peer.sh, single thread), then thread scaling (1 and 2 threads, or THREADS) of
# a sweep (scenarios/jobs/lab-pf-sweep.json with 4 trials per point) and of one trial at
# N = BIG_N (default 10^6; the lab-recorded run, about a minute per thread count on this
# machine kind). Wall times: noisy on a shared machine, compare the ratios of one run.
# Usage: bench/side_by_side.sh [BUILD_DIR]     (env: PEER_NS="100 1000 10000", BIG_N, THREADS)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
threads=${THREADS:-2}
big_n=${BIG_N:-1000000}
[ -x "$build/mcbench" ] || { echo "side_by_side: build $build/mcbench first (make build)" >&2; exit 2; }
for n in ${PEER_NS:-100 1000 10000}; do
  bench/compare_peer.sh "$build" "$n" 1
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
wall() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timing']['wall_s'])" "$1"; }
scale() {  # name spec: runs the spec on 1 and $threads threads, prints both walls and the ratio
  "$build/mcbench" run "$2" -o "$tmp/one.json" --threads 1 --quiet >/dev/null
  "$build/mcbench" run "$2" -o "$tmp/many.json" --threads "$threads" --quiet >/dev/null
  /usr/bin/python3 - "$1" "$(wall "$tmp/one.json")" "$(wall "$tmp/many.json")" "$threads" <<'PY'
import sys
name, one, many, t = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
print(f"{name}: 1 thread {one:.2f} s, {t} threads {many:.2f} s, speed-up {one / many:.2f}x")
PY
}
/usr/bin/python3 - scenarios/jobs/lab-pf-sweep.json "$tmp/sweep.json" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["trials"] = 4
json.dump(spec, open(sys.argv[2], "w"))
PY
scale "sweep lab-pf-sweep (4 points x 4 trials)" "$tmp/sweep.json"
cat >"$tmp/big.json" <<JSON
{"version": 1, "name": "one-big-trial", "scenario": "lab-recorded", "trials": 1, "seed": 1,
 "filter": {"type": "particle", "particles": $big_n, "init": {"type": "pose"}}}
JSON
scale "one lab-recorded trial at N = $big_n" "$tmp/big.json"
