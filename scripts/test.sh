#!/usr/bin/env bash
# Set-up, Release build, and the whole test suite through ctest; then the unit tests of core,
# identification and adaptive once more under AddressSanitizer and UndefinedBehaviorSanitizer,
# with assertions on (Eigen's bounds checks included), in build-asan/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
  -DPASSIVEARM_SANITIZE="address;undefined" -DPASSIVEARM_BUILD_BENCHMARKS=OFF > /dev/null
sanitized=(core_model_tests core_control_tests core_sim_tests identification_tests adaptive_tests)
cmake --build build-asan -j"$(nproc)" --target "${sanitized[@]}"
for t in "${sanitized[@]}"; do
  echo "== $t (ASan + UBSan)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-asan/tests/$t" --gtest_brief=1
done
