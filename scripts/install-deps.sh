#!/usr/bin/env bash
# Installs the Debian packages mcbench needs, only those that are missing.
# Runs apt-get (update first) when root; otherwise prints the command to run.
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libtbb-dev nlohmann-json3-dev
          libcpp-httplib-dev libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev
          python3-numpy
          slurm-wlm munge  # the tests' one-node Slurm cluster (tests/slurm/)
          clang libclang-rt-14-dev llvm  # clang + compiler-rt: fuzzing and sanitizers (scripts/ci-hardening.sh)
          ninja-build)  # the hardening builds' generator (scripts/ci-hardening.sh)
packages+=(zlib1g-dev)  # the lab map as PNG for the dashboard (server/serve/png_writer.cpp)
# The dashboard's browser tests: Debian's chromium (headless) and a font for its screenshots;
# Node.js for the npm packages: Debian's nodejs + npm, unless a node is already on PATH (e.g.
# NodeSource's nodejs, which bundles npm and conflicts with Debian's npm).
packages+=(chromium fonts-dejavu-core)
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exec "$(dirname "$0")/install-web-deps.sh"
echo "install-deps: missing packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: run as root: apt-get update && apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
[ -n "${MCB_APT_UPDATED:-}" ] || apt-get update  # .ci/run has just run it
apt-get install -y --no-install-recommends "${missing[@]}"
exec "$(dirname "$0")/install-web-deps.sh"  # then the dashboard's npm packages
