#!/usr/bin/env bash
# Configures build-sanitize/ (clang, ASan + UBSan, libFuzzer coverage, no MPI): the build that
# scripts/sanitize.sh and scripts/fuzz.sh share. Debug information is line tables only (-g1):
# the sanitizers' reports keep their file:line stack traces, and the build is about a fifth
# faster than with full -g (identification/src/equation_error.cpp: 80 s -> 65 s).
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" -DPASSIVEARM_SANITIZE="address;undefined" \
  -DPASSIVEARM_FUZZ=ON -DPASSIVEARM_WITH_MPI=OFF -DPASSIVEARM_BUILD_BENCHMARKS=OFF > /dev/null
