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

// `base`: the step config the sweeps vary (fig5a_realistic, or hardware_fig5a for the
// calibrated profile, docs/hardware_profile.md), written into OUTPUT/`folder`. With
// `excite_on_base` the identification's excitation run gets the base's unmodelled friction,
// sensors and drive (the same plant as the steps); otherwise excite_realistic's own.
RobustnessStudy RunRobustnessStudy(const std::string& configs_dir, const std::string& output_dir,
                                   int samples, int jobs,
                                   const std::string& base = "fig5a_realistic",
                                   const std::string& folder = "robustness",
                                   bool excite_on_base = false);

}  // namespace passivearm::experiments
