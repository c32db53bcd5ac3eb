#!/usr/bin/env bash
# Installs the npm packages the tests use (src/link/node: node-mavlink, the independent MAVLink
# implementation the codec is checked against). Test-only: nothing mavoid runs needs them.
# Does nothing when node_modules matches the lock file; otherwise runs `npm ci` (from the
# registry npm is configured with).
set -euo pipefail
cd "$(dirname "$0")/.."
for dir in src/link/node; do
  stamp="$dir/node_modules/.package-lock.json"
  if [ -f "$stamp" ] && [ "$stamp" -nt "$dir/package-lock.json" ]; then
    continue
  fi
  echo "install-node-test-deps: npm ci in $dir" >&2
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error > /dev/null)
done
