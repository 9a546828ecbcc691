// The timed part of a plant benchmark, shared by bench_plant and bench_against_commit (which
// also builds in older trees, so it uses nothing newer than Experiment::Run): the Experiment
// made outside the timing and `rec` reused across the runs, as a sweep worker reuses it (a fresh
// one per run adds the page faults of touching new memory to every run).
#pragma once

#include <benchmark/benchmark.h>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"

namespace passivearm::experiments {

inline void TimeRuns(benchmark::State& state, const LoadedConfig& lc, Recording& rec) {
  for (auto _ : state) {
    state.PauseTiming();
    Experiment experiment(lc.config, lc.source);
    state.ResumeTiming();
    const LoopResult r = experiment.Run(rec);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(rec.state_q.data());
  }
}

}  // namespace passivearm::experiments
