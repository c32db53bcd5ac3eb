#!/usr/bin/env bash
# Every test: the unit, property and real-data tests, the CLI tests, the MAVLink codec's check
# against node-mavlink and the live tests of mavoid sim and mavoid cockpit (node-mavlink on both
# ends, the page in headless Chromium) on a Release build; the unit tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer; each file parser's, the command line's, the
# MAVLink parser's and the simulated vehicle's libFuzzer target for a short run
# (scripts/fuzz-long.sh runs them for minutes); and the quick planner, simulation and codec
# benchmarks, to show they still run (scripts/bench-link.sh adds the cockpit's load).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
scripts/install-deps.sh
scripts/fetch-test-data.sh
scripts/install-node-test-deps.sh

echo "== Release build and tests"
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$jobs"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and unit tests"
quietly() { "$@" > build-step.log 2>&1 || { tail -40 build-step.log; exit 1; }; rm -f build-step.log; }
quietly cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAVOID_SANITIZE=ON -DMAVOID_BENCH=OFF
quietly cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -L unit

echo "== libFuzzer targets (${MAVOID_FUZZ_SECONDS:-20} s each)"
CC=clang CXX=clang++ quietly cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAVOID_FUZZ=ON \
  -DMAVOID_TESTS=OFF -DMAVOID_BENCH=OFF
quietly cmake --build build-fuzz -j "$jobs" --target fuzz_world_json fuzz_dem fuzz_footprints fuzz_scenario fuzz_cli fuzz_mavlink fuzz_vehicle_link
for target in world_json dem footprints scenario cli mavlink vehicle_link; do
  work=$(mktemp -d)
  cp fuzz/corpus/"$target"/* "$work"/
  build-fuzz/bin/fuzz_"$target" -max_total_time="${MAVOID_FUZZ_SECONDS:-20}" -rss_limit_mb=4096 -timeout=10 \
    "$work" > build-fuzz/fuzz_"$target".log 2>&1 || { tail -40 build-fuzz/fuzz_"$target".log; exit 1; }
  echo "fuzz_$target: $(grep -E '^Done [0-9]+ runs' build-fuzz/fuzz_"$target".log | tail -1), $(ls "$work" | wc -l) corpus files, no crash"
  rm -rf "$work"
done

echo "== Quick planner, simulation and codec benchmarks"
if [ -x build/bin/mavoid_bench_planner ]; then
  build/bin/mavoid_bench_planner --quick
fi
if [ -x build/bin/mavoid_bench_sim ]; then
  build/bin/mavoid_bench_sim --benchmark_filter='fly_' --benchmark_min_time=0.2
fi
if [ -x build/bin/mavoid_bench_replan ]; then
  build/bin/mavoid_bench_replan --benchmark_filter=replan_paper_city
fi
if [ -x build/bin/mavoid_bench_link ]; then
  node src/link/node/codec_bench.mjs build/bin/mavoid_bench_link
fi
echo "all tests passed"
