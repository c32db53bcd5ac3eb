#!/usr/bin/env bash
# The default job: install what is missing, build, then plan a path through the paper's random
# city (§VI.B: 30 m streets, 50 m buildings, 10 x 10 blocks, 50 m turn radius, constant
# altitude 50 m, corner to corner) in anytime mode and write the results to out/plan/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
# Anytime mode with an iteration budget: a short path, and the same one on every machine.
build/bin/mavoid plan --anytime --max-iterations 20000 --time-limit 10 --out out/plan "$@"
