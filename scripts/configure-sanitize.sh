#!/usr/bin/env bash
# Configures build-sanitize/ (clang, ASan + UBSan, libFuzzer coverage, no MPI): the build that
# scripts/sanitize.sh and scripts/fuzz.sh share.
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" -DPASSIVEARM_SANITIZE="address;undefined" \
  -DPASSIVEARM_FUZZ=ON -DPASSIVEARM_WITH_MPI=OFF -DPASSIVEARM_BUILD_BENCHMARKS=OFF > /dev/null
