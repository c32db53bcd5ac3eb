#!/usr/bin/env bash
# Installs the Debian 12 packages mavoid builds and tests with. Does nothing when they are all
# present already; otherwise runs apt-get once. See docs/dependencies.md for what each is for.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang libclang-rt-14-dev            # libFuzzer targets and the sanitizer build
  libgtest-dev libgmock-dev libbenchmark-dev
  libeigen3-dev
  libgdal-dev gdal-bin libgeographiclib-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libyaml-cpp-dev
  libcpp-httplib-dev                  # the cockpit's HTTP server
  chromium                            # the cockpit page's browser test (headless)
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
)

# The test-data fetch, the cockpit page's three.js and the tests' node-mavlink need npm (and
# node), the fetch python3; use the machine's own when it has them.
command -v npm > /dev/null || packages+=(npm)
command -v python3 > /dev/null || packages+=(python3)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
