#!/usr/bin/env bash
# Installs the npm package the cockpit's page is built with (src/apps/cockpit/web: three.js for
# its 3-D view), from the lock file. Does nothing when node_modules matches it. Without npm, or
# when the registry cannot be reached, the build goes on and the page draws its 2-D view only.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=src/apps/cockpit/web
stamp="$dir/node_modules/.package-lock.json"
if [ -f "$stamp" ] && [ "$stamp" -nt "$dir/package-lock.json" ]; then
  exit 0
fi
if ! command -v npm > /dev/null; then
  echo "install-web-deps: no npm: the cockpit's page will have no 3-D view" >&2
  exit 0
fi
echo "install-web-deps: npm ci in $dir" >&2
(cd "$dir" && npm ci --no-audit --no-fund --loglevel=error > /dev/null) ||
  echo "install-web-deps: npm ci failed: the cockpit's page will have no 3-D view" >&2
