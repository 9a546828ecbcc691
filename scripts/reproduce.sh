#!/usr/bin/env bash
# Set-up, Release build, then the main job: passivearm reproduce into out/reproduce.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/experiments/passivearm reproduce -o out/reproduce --overwrite
