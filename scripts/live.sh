#!/usr/bin/env bash
# The simulator and the cockpit together, live: mavoid sim flies a scenario as a MAVLink vehicle
# and mavoid cockpit shows it at http://127.0.0.1:8080/ (open it in a browser). Ctrl-C stops both;
# the link is recorded in out/cockpit/link.tlog. Usage: scripts/live.sh [SCENARIO [SIM OPTIONS...]]
#   scripts/live.sh                                  # the default job's city with its two pop-ups
#   scripts/live.sh scenarios/fig10.yaml --speed 2
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/paper-city-popups.yaml}
shift || true
[ -x build/bin/mavoid ] || scripts/build.sh
build/bin/mavoid cockpit --scenario "$scenario" --mavlink udpin:127.0.0.1:14550 --http 127.0.0.1:8080 &
cockpit=$!
# TERM, not INT: a script's background jobs ignore SIGINT. Each stops cleanly on the first one.
trap 'kill -TERM $cockpit $sim 2>/dev/null; wait' INT TERM EXIT
sleep 1
build/bin/mavoid sim --scenario "$scenario" --anytime --max-iterations 20000 --time-limit 10 \
  --mavlink udpout:127.0.0.1:14550 --out out/live "$@" &
sim=$!
wait $sim || true
echo "live: the flight has ended; the cockpit goes on showing it until Ctrl-C" >&2
wait $cockpit
