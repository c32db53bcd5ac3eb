#!/usr/bin/env bash
# The link's and the cockpit's benchmarks (docs/benchmarks.md, "The link and the cockpit"):
#  1. the MAVLink codec beside node-mavlink, same telemetry mix, one run (a few seconds);
#  2. the cockpit serving 0 and 50 pages while mavoid sim flies the default job's city live in
#     real time: what each page gets, the delay, and the simulator's pace (about a minute).
# Usage: scripts/bench-link.sh [SECONDS [PAGES,PAGES,...]]   (defaults 20 and 0,50)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/mavoid ] && [ -x build/bin/mavoid_bench_link ] || scripts/build.sh
[ -d src/link/node/node_modules/node-mavlink ] || scripts/install-node-test-deps.sh
echo "== The MAVLink codec, beside node-mavlink"
node src/link/node/codec_bench.mjs build/bin/mavoid_bench_link
echo
echo "== The cockpit under load, beside no page, with mavoid sim live"
node src/apps/cockpit/test/bench_load.mjs build/bin/mavoid . out/bench-link "${1:-20}" "${2:-0,50}"
echo "(every run: out/bench-link/bench_load.json)"
