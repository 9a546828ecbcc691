#!/usr/bin/env bash
# The sanitizer stage of the test suite, in build-sanitize/ with clang: AddressSanitizer (leaks
# included) and UndefinedBehaviorSanitizer, assertions on (Eigen's bounds checks included), -O1.
#   1. the unit tests of core, identification and adaptive;
#   2. the malformed-input corpus (tests/experiments/corpus) through the sanitized CLI;
#   3. every fuzz target for FUZZ_SECONDS (default 30) s from its seeds and past findings
#      (scripts/fuzz.sh).
# MPI is left out of this build (-DPASSIVEARM_WITH_MPI=OFF: LeakSanitizer reports libmpi's own
# leaks); the Release stage runs the MPI tests. Any finding fails the script.
# Usage: scripts/sanitize.sh   (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
bash scripts/configure-sanitize.sh
unit=(core_model_tests core_control_tests core_sim_tests identification_tests adaptive_tests)
cmake --build build-sanitize -j"$(nproc)" --target "${unit[@]}" passivearm
for t in "${unit[@]}"; do
  echo "== $t (ASan + UBSan)"
  "build-sanitize/tests/$t" --gtest_brief=1
done
echo "== malformed-input corpus (ASan + UBSan CLI)"
/usr/bin/python3 tests/experiments/corpus.py build-sanitize/experiments/passivearm \
  tests/experiments/corpus build-sanitize/corpus_work
bash scripts/fuzz.sh
