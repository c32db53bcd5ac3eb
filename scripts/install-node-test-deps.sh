#!/usr/bin/env bash
# Installs the npm packages the tests use: src/link/node (node-mavlink, the independent MAVLink
# implementation the codec is checked against) and src/apps/cockpit/test (playwright-core, which
# drives Debian's chromium; its own browser download is skipped). Test-only: nothing mavoid runs
# needs them.
# Does nothing when node_modules matches the lock file; otherwise runs `npm ci` (from the
# registry npm is configured with).
set -euo pipefail
cd "$(dirname "$0")/.."
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
for dir in src/link/node src/apps/cockpit/test; do
  stamp="$dir/node_modules/.package-lock.json"
  if [ -f "$stamp" ] && [ "$stamp" -nt "$dir/package-lock.json" ]; then
    continue
  fi
  echo "install-node-test-deps: npm ci in $dir" >&2
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error > /dev/null)
done
