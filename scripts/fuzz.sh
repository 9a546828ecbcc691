#!/usr/bin/env bash
# The fuzz targets of tests/fuzz as libFuzzer binaries, with AddressSanitizer and
# UndefinedBehaviorSanitizer (clang), in build-sanitize/: every seed and past finding is
# replayed, then each target is fuzzed for FUZZ_SECONDS (default 30) seconds from the seeds. A
# finding is written to build-sanitize/findings/TARGET/ and fails the script: add it to
# tests/fuzz/findings/TARGET/ with its fix, and every build replays it from then on.
# Usage: scripts/fuzz.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-30}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config model_file sweep csv_import log)

bash scripts/configure-sanitize.sh
cmake --build build-sanitize -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

seeds_config=(experiments/configs tests/experiments/bad_configs)
seeds_model_file=(data/lab_arm/nominal.yaml data/double_pendulum_c0/lab_model.yaml
                  tests/experiments/bad_configs/models)
seeds_sweep=(experiments/sweeps tests/experiments/sweeps)
seeds_csv_import=(tests/fuzz/seeds/csv_import)
seeds_log=(tests/fuzz/seeds/log)

status=0
for t in "${targets[@]}"; do
  corpus="build-sanitize/corpus/$t"
  findings="build-sanitize/findings/$t"
  rm -rf "$corpus" "$findings"
  mkdir -p "$corpus" "$findings"
  declare -n seeds="seeds_$t"
  for s in "${seeds[@]}" "tests/fuzz/findings/$t"; do
    if [ -d "$s" ]; then find "$s" -type f -exec cp -t "$corpus" {} +; else cp "$s" "$corpus"; fi
  done
  echo "== fuzz_$t: $(ls "$corpus" | wc -l) seeds, ${seconds} s"
  # -timeout: one input taking 10 s is a finding (a hang); -rss_limit_mb: so is 2 GB.
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build-sanitize/tests/fuzz/fuzz_$t" "$corpus" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1 \
      2> "build-sanitize/fuzz_$t.log"; then
    echo "fuzz_$t: FINDING (build-sanitize/fuzz_$t.log, $findings/)"
    tail -40 "build-sanitize/fuzz_$t.log"
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-sanitize/fuzz_$t.log" | tr '\n' ' '
  echo
done
exit $status
