// The adaptive-control comparison of `passivearm reproduce` (issue 7): each adaptive experiment
// (adaptive_tipload_start, adaptive_tipload_midrun, adaptive_param_error) run three ways — the
// fixed starting model (no adaptation), the adaptive law, and the plant's true model — with the
// tracking of the controlled coordinate, how far the compensating coordinate strays from the
// true-model run, and how soon the estimate comes within 5% of the truth.
#pragma once

#include <string>
#include <vector>

namespace passivearm::experiments {

inline const std::vector<std::string>& AdaptiveSet() {
  static const std::vector<std::string> kSet = {"adaptive_tipload_start", "adaptive_tipload_midrun",
                                                "adaptive_param_error"};
  return kSet;
}

struct AdaptiveRow {
  std::string experiment, variant;  // variant: fixed | adaptive | true model
  double final_error = 0.0;         // mean |y_d - y_true| over the final window, m
  double rms_error = 0.0;           // rms of y_d - y_true over the run, m
  double stray = 0.0;               // max |x - x_true-model| over the run, m
  double time_to_5_percent = 0.0;   // s (adaptive only; NaN otherwise or never)
  std::string status;
};

// Runs the study; the adaptive variants' result files go to `output_dir` (overwritten only
// with `overwrite`).
std::vector<AdaptiveRow> RunAdaptiveStudy(const std::string& configs_dir,
                                          const std::string& output_dir, bool overwrite);

// The report section (markdown).
std::string AdaptiveSection(const std::vector<AdaptiveRow>& rows);

}  // namespace passivearm::experiments
