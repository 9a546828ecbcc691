// The paper's robustness table, extended (`passivearm reproduce`, issue 8): a Monte Carlo sweep
// of the Fig. 5 steps (realistic sensors) over two scenarios — the nominal arm and 0.5 kg at the
// tip — and three controller models — the nominal model, a model identified from an excitation
// run on the same plant, and the adaptive law (RLS on the tip mass) — with the second link's
// mass drawn within ±5% in every run.
#pragma once

#include <string>

namespace passivearm::experiments {

struct RobustnessStudy {
  std::string table;  // markdown, from `passivearm table`'s aggregation
  // One paragraph measured from the runs: how the nominal model's measured error changes with
  // the tip load, against the paper's trend and one encoder count at the tip.
  std::string trend;
  int runs = 0, failures = 0;
  double wall_seconds = 0.0;
  std::string folder;  // the sweeps' output (one folder per scenario)
};

RobustnessStudy RunRobustnessStudy(const std::string& configs_dir, const std::string& output_dir,
                                   int samples, int jobs);

}  // namespace passivearm::experiments
