#!/usr/bin/env bash
# The default job: install what is missing, build, then plan a path through the paper's random
# city (§VI.B: 30 m streets, 10 x 10 blocks, 50 m turn radius, constant altitude 50 m, corner to
# corner) and fly it in the simulator (§VI.A, §VII.A: 6-DOF aircraft, wind 30 % of airspeed with
# Dryden gusts, noisy sensors, the autopilot flying the kappa-corners) with two pop-up towers
# the map does not hold standing on the planned path, which the laser finds and the reactive
# planner (§IV) flies round; the report goes to out/fly/ (open out/fly/report.html).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
# Anytime mode with an iteration budget: a short path, and the same one on every machine.
build/bin/mavoid fly --scenario scenarios/paper-city-popups.yaml --anytime --max-iterations 20000 --time-limit 10 \
  --out out/fly "$@"
