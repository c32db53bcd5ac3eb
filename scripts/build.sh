#!/usr/bin/env bash
# Configures and builds mavoid into build/ (Release, unit tests and benchmarks included).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
scripts/install-web-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAVOID_BENCH=ON > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$jobs" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
rm -f build.log
