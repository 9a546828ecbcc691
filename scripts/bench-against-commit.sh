#!/usr/bin/env bash
# Times this checkout's 10 s Fig. 5a run against an older commit's in one harness
# (bench/against_commit.cpp and timed_runs.hpp, compiled in both trees): ROUNDS rounds
# alternating which build runs first, the two binaries at paths of equal length, each row's
# median of 5 repetitions per round, then per round the ratio old / new
# (bench/against_commit_summary.py).
#   usage: scripts/bench-against-commit.sh [--instructions] COMMIT [ROUNDS]
#          [ROW | OLDROW=NEWROW]...
#   ROW: INTEGRATOR:TOL[:RESTART], rtol = atol = TOL (default cvode_adams:1e-12:continued), run
#   by both builds; OLDROW=NEWROW compares two different rows (say the old default against a
#   looser tolerance of the same accuracy).
# --instructions: instead of the timed rounds (ROUNDS is then ignored), one run of each row
# under callgrind in each build, and the ratio of the instructions executed in Experiment::Run
# (which do not drift with the machine as times do; nor are they times).
# Builds (Release) the commit's tree under out/against/COMMIT and this checkout in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
instructions=0
if [ "${1:-}" = --instructions ]; then
  instructions=1
  shift
  command -v valgrind > /dev/null || {
    echo "--instructions: expected valgrind installed (apt-get install valgrind), got none" >&2
    exit 2
  }
fi
if [ $# -lt 1 ]; then
  echo "usage: scripts/bench-against-commit.sh [--instructions] COMMIT [ROUNDS]" \
    "[ROW | OLDROW=NEWROW]..." >&2
  exit 2
fi
commit=$(git rev-parse --verify --quiet "$1^{commit}") || {
  echo "COMMIT: expected a commit of this repository, got '$1'" >&2
  exit 2
}
shift
rounds=12
if [ $# -gt 0 ] && [[ $1 =~ ^[0-9]+$ ]]; then
  [ "$1" -gt 0 ] || { echo "ROUNDS: expected a whole number > 0, got '$1'" >&2; exit 2; }
  rounds=$1
  shift
fi
pairs=("$@")
[ ${#pairs[@]} -gt 0 ] || pairs=(cvode_adams:1e-12:continued)
old_rows=() new_rows=()
for p in "${pairs[@]}"; do
  old_rows+=("${p%%=*}")
  new_rows+=("${p#*=}")
done
mapfile -t old_rows < <(printf '%s\n' "${old_rows[@]}" | awk '!seen[$0]++')
mapfile -t new_rows < <(printf '%s\n' "${new_rows[@]}" | awk '!seen[$0]++')

short=$(git rev-parse --short "$commit")
work=out/against/$short
if [ ! -f "$work/src/CMakeLists.txt" ]; then
  rm -rf "$work/src"
  mkdir -p "$work/src"
  git archive "$commit" | tar -x -C "$work/src"
  if ! grep -q bench_against_commit "$work/src/bench/CMakeLists.txt"; then
    {
      echo 'add_executable(bench_against_commit against_commit.cpp)'
      echo 'target_link_libraries(bench_against_commit PRIVATE passivearm::experiments'
      echo '                      benchmark::benchmark)'
    } >> "$work/src/bench/CMakeLists.txt"
  fi
fi
# This checkout's harness in the old tree too (copied only when changed: no needless rebuild).
for f in against_commit.cpp timed_runs.hpp; do
  cmp -s "bench/$f" "$work/src/bench/$f" || cp "bench/$f" "$work/src/bench/$f"
done
if [ ! -f "$work/build/CMakeCache.txt" ] &&
  ! cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
    > "$work/configure.log" 2>&1; then
  echo "configuring $short's tree failed: see $work/configure.log" >&2
  exit 1
fi
if ! cmake --build "$work/build" -j"$(nproc)" --target bench_against_commit \
  > "$work/build.log" 2>&1; then
  echo "building the harness in $short's tree failed (its API may predate the harness):" \
    "see $work/build.log" >&2
  exit 1
fi
[ -f build/CMakeCache.txt ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
grep -q '^CMAKE_BUILD_TYPE:STRING=Release$' build/CMakeCache.txt || {
  echo "build/: expected a Release build (scripts/build.sh)," \
    "got $(grep '^CMAKE_BUILD_TYPE' build/CMakeCache.txt)" >&2
  exit 2
}
cmake --build build -j"$(nproc)" --target bench_against_commit > /dev/null

# Where a binary lies moves its stack and with it which addresses alias: equal path lengths.
mkdir -p "$work/A" "$work/B" "$work/rounds"
cp "$work/build/bench/bench_against_commit" "$work/A/harness"
cp build/bench/bench_against_commit "$work/B/harness"
if [ "$instructions" = 1 ]; then
  count() {  # the instructions of one run of row $2 by harness $1
    valgrind --tool=callgrind --callgrind-out-file=/dev/null \
      --toggle-collect='passivearm::experiments::Experiment::Run*' "$1" --once "$2" 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  echo "$short (old) against this checkout (new), fig5a_ideal 10 s, instructions in one run:"
  for p in "${pairs[@]}"; do
    a=${p%%=*} b=${p#*=}
    label=$([ "$a" = "$b" ] && echo "$a" || echo "$a (old) against $b (new)")
    old=$(count "$work/A/harness" "$a") new=$(count "$work/B/harness" "$b")
    if ! "$work/A/harness" --once "$a" 2> /dev/null; then
      echo "$label: skipped, the older commit cannot run it"
    elif ! "$work/B/harness" --once "$b" 2> /dev/null; then
      echo "$label: skipped, this checkout cannot run it"
    else
      awk -v l="$label" -v o="$old" -v n="$new" 'BEGIN {
        printf "%s: old %.4g M, new %.4g M, old / new %.2f\n", l, o / 1e6, n / 1e6, o / n }'
    fi
  done
  exit 0
fi
rm -f "$work"/rounds/*.json
flags=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json)
for k in $(seq 1 "$rounds"); do
  if [ $((k % 2)) -eq 1 ]; then order="A B"; else order="B A"; fi
  for side in $order; do
    if [ "$side" = A ]; then
      "$work/A/harness" "${flags[@]}" "${old_rows[@]}" > "$work/rounds/old_$k.json" 2> /dev/null
    else
      "$work/B/harness" "${flags[@]}" "${new_rows[@]}" > "$work/rounds/new_$k.json" 2> /dev/null
    fi
  done
done
echo "$short (old) against this checkout (new), fig5a_ideal 10 s:"
/usr/bin/python3 bench/against_commit_summary.py "$work/rounds" "${pairs[@]}"
