#!/usr/bin/env bash
# Set-up, Release build, and the whole test suite through ctest; then the sanitizer stage
# (scripts/sanitize.sh, clang: the unit tests of core, identification and adaptive, the
# malformed-input corpus and every fuzz target under AddressSanitizer and
# UndefinedBehaviorSanitizer, in build-sanitize/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600

bash scripts/sanitize.sh
