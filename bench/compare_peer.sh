#!/usr/bin/env bash
# Single-thread particle filter throughput on the recorded lab run at N particles, mcbench vs the
# numpy peer (../shared/peers/pf_numpy.py), measured in the same run, alternating, best of R.
# Usage: bench/compare_peer.sh [BUILD_DIR] [N] [R]     (defaults: build/release 1000 3)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
n=${2:-1000}
reps=${3:-3}
peer=../shared/peers/pf_numpy.py
[ -x "$build/mcbench" ] || { echo "compare_peer: build $build/mcbench first (make build)" >&2; exit 2; }
[ -f "$peer" ] || { echo "compare_peer: $peer not found" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/spec.json" <<JSON
{"version": 1, "name": "peer-compare", "scenario": "lab-recorded", "trials": 3, "seed": 1,
 "threads": 1, "filter": {"type": "particle", "particles": $n, "init": {"type": "pose"}}}
JSON
best_mcb=0
best_peer=0
for ((i = 0; i < reps; i++)); do
  "$build/mcbench" run "$tmp/spec.json" -o "$tmp/r.json" --quiet >/dev/null
  mcb=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['points'][0]['timing']['particle_steps_per_s'])" "$tmp/r.json")
  # The peer's numpy is slowed by OPENBLAS_CORETYPE/L2_SIZE where they are set (see the env doc):
  # unset both for this command only.
  ns=$(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$peer" run -N "$n" |
       /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['ns_per_particle_step'])")
  peer_rate=$(/usr/bin/python3 -c "print(1e9 / $ns)")
  best_mcb=$(/usr/bin/python3 -c "print(max($best_mcb, $mcb))")
  best_peer=$(/usr/bin/python3 -c "print(max($best_peer, $peer_rate))")
done
/usr/bin/python3 - "$best_mcb" "$best_peer" "$n" <<'PY'
import sys
mcb, peer, n = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
print(f"particle filter, lab-recorded, N={n}, 1 thread (best of runs)")
print(f"  mcbench     {mcb / 1e6:8.1f} M particle-steps/s  ({1e9 / mcb:6.1f} ns per particle-step)")
print(f"  numpy peer  {peer / 1e6:8.1f} M particle-steps/s  ({1e9 / peer:6.1f} ns per particle-step)")
print(f"  ratio       {mcb / peer:8.2f}x")
PY
