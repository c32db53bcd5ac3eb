#!/usr/bin/env bash
# The libFuzzer targets for longer, nightly-style: MAVOID_FUZZ_MINUTES each (default 5). New
# inputs that reach new code are merged into fuzz/corpus/<target>/, so what a long run finds
# the short run in scripts/test.sh replays from then on; commit them. A crash stops the script
# with the input that caused it left in build-fuzz/ (crash-*), for a test to be made from it.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${MAVOID_FUZZ_MINUTES:-5}
targets=(world_json dem footprints scenario cli mavlink vehicle_link)
scripts/install-deps.sh
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAVOID_FUZZ=ON \
  -DMAVOID_TESTS=OFF -DMAVOID_BENCH=OFF > /dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}" > /dev/null
for target in "${targets[@]}"; do
  work=$(mktemp -d)
  cp fuzz/corpus/"$target"/* "$work"/
  echo "== fuzz_$target for $minutes min"
  (cd build-fuzz && bin/fuzz_"$target" -max_total_time=$((minutes * 60)) -rss_limit_mb=4096 -timeout=10 "$work" > fuzz_"$target"-long.log 2>&1) ||
    { tail -40 build-fuzz/fuzz_"$target"-long.log; exit 1; }
  before=$(ls fuzz/corpus/"$target" | wc -l)
  build-fuzz/bin/fuzz_"$target" -merge=1 fuzz/corpus/"$target" "$work" > /dev/null 2>&1
  echo "fuzz_$target: $(grep -E '^Done [0-9]+ runs' build-fuzz/fuzz_"$target"-long.log | tail -1);" \
    "corpus $before -> $(ls fuzz/corpus/"$target" | wc -l) files"
  rm -rf "$work"
done
