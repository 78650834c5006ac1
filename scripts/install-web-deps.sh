#!/usr/bin/env bash
# Installs the dashboard's npm packages (Vega, Vega-Lite, vega-embed, playwright-core) into
# web/node_modules exactly as web/package-lock.json pins them. Runs `npm ci` only when
# web/node_modules is missing or older than the lock file, so a second run needs no network.
# Called at the end of scripts/install-deps.sh.
set -euo pipefail
web="$(cd "$(dirname "$0")/.." && pwd)/web"
if [ -f "$web/node_modules/.package-lock.json" ] &&
   [ ! "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  exit 0
fi
command -v npm >/dev/null 2>&1 || { echo "install-web-deps: npm is missing (scripts/install-deps.sh installs it)" >&2; exit 1; }
echo "install-web-deps: npm ci in $web"
cd "$web"
npm ci --no-audit --no-fund
