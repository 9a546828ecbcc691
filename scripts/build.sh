#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds passivearm (Release) in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
