#!/usr/bin/env bash
# Single-thread particle filter throughput and accuracy on the recorded lab run at N particles,
# mcbench vs the numpy peer (../shared/peers/pf_numpy.py), measured in the same run, alternating,
# best of R. mcbench runs twice per round: its defaults (progressive correction, the mean's Monte
# Carlo error in the covariance, post-resampling regularisation), and configured as the peers'
# algorithm, a plain bootstrap filter (systematic resampling when ESS < N/2, nothing else:
# "tempering": false, "variance_lag": 0, "regularization": 0), which is the like-for-like
# comparison with the peer (and with Beluga, ../shared/peers/README.md). RMSE: mcbench's
# position_rmse (mean of 3 trials) and the peer's pos_rmse (one trial, its own 2 m rule).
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
cat >"$tmp/default.json" <<JSON
{"version": 1, "name": "peer-compare", "scenario": "lab-recorded", "trials": 3, "seed": 1,
 "threads": 1, "filter": {"type": "particle", "particles": $n, "init": {"type": "pose"}}}
JSON
cat >"$tmp/plain.json" <<JSON
{"version": 1, "name": "peer-compare-plain", "scenario": "lab-recorded", "trials": 3, "seed": 1,
 "threads": 1, "filter": {"type": "particle", "particles": $n, "init": {"type": "pose"},
 "tempering": false, "variance_lag": 0, "regularization": 0}}
JSON
# Prints "particle_steps_per_s position_rmse" of a result file.
read_result() {
  /usr/bin/python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['points'][0]
print(p['timing']['particle_steps_per_s'], p['metrics']['position_rmse']['mean'])" "$1"
}
best_default=0 best_plain=0 best_peer=0
for ((i = 0; i < reps; i++)); do
  "$build/mcbench" run "$tmp/default.json" -o "$tmp/d.json" --quiet >/dev/null
  read -r rate rmse_default < <(read_result "$tmp/d.json")
  best_default=$(/usr/bin/python3 -c "print(max($best_default, $rate))")
  "$build/mcbench" run "$tmp/plain.json" -o "$tmp/p.json" --quiet >/dev/null
  read -r rate rmse_plain < <(read_result "$tmp/p.json")
  best_plain=$(/usr/bin/python3 -c "print(max($best_plain, $rate))")
  # The peer's numpy is slowed by OPENBLAS_CORETYPE/L2_SIZE where they are set (see the env doc):
  # unset both for this command only.
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$peer" run -N "$n" >"$tmp/peer.json"
  read -r ns rmse_peer < <(/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1]))
print(m['ns_per_particle_step'], m['pos_rmse'])" "$tmp/peer.json")
  best_peer=$(/usr/bin/python3 -c "print(max($best_peer, 1e9 / $ns))")
done
/usr/bin/python3 - "$n" "$best_default" "$rmse_default" "$best_plain" "$rmse_plain" "$best_peer" \
  "$rmse_peer" <<'PY'
import sys
n = sys.argv[1]
default, rmse_default, plain, rmse_plain, peer, rmse_peer = map(float, sys.argv[2:])
print(f"particle filter, lab-recorded, N={n}, 1 thread (best of runs)")
def row(name, rate, rmse, ratio=True):
    tail = f"  {rate / peer:6.2f}x the peer" if ratio else ""
    print(f"  {name:<34} {rate / 1e6:7.1f} M particle-steps/s ({1e9 / rate:6.1f} ns)"
          f"  RMSE {rmse:.3f} m{tail}")
row("mcbench, defaults", default, rmse_default)
row("mcbench, plain (the peers' filter)", plain, rmse_plain)
row("numpy peer", peer, rmse_peer, ratio=False)
print(f"  ratio       {default / peer:8.2f}x (defaults), {plain / peer:.2f}x (plain)")
PY
