// `passivearm budget`: which error source sets the steady-state error. The config's error
// sources (encoders, velocity estimate, noise, DAC, delay, jitter, unmodelled friction,
// stiction, parameter error) are switched off and on: all off, each alone, all, and all but
// each, with the nominal plant and with a tip load, over several seeds. Every variant is the
// config with some sources set back to their defaults; nothing else changes.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "passivearm/experiments/config.hpp"
#include "passivearm/experiments/source_map.hpp"

namespace passivearm::experiments {

// One error source: its name, what it is in the config, whether a config has it, and the config
// with it switched off (its defaults).
struct ErrorSource {
  const char* name;
  const char* what;
  std::function<bool(const ExperimentConfig&)> present;
  std::function<void(ExperimentConfig&)> off;
};
const std::vector<ErrorSource>& ErrorSources();

struct BudgetOptions {
  std::vector<std::string> sources;  // names; empty: every source the config has
  int seeds = 5;                     // runs per variant and load: seed, seed + 1, ...
  double load = 0.5;                 // kg at the plant's tip for the second column (0: none)
  int jobs = 0;                      // worker threads (0: all cores)
  void Validate() const;             // throws InvalidInput naming the field
};

// One row: a variant (the sources on), a load, one controlled coordinate's steady-state error
// (true position, over the config's final window) over the seeds.
struct BudgetRow {
  std::string variant;               // none | only S | all | all but S
  std::vector<std::string> sources;  // on in this variant
  double load = 0.0;                 // kg
  std::string coordinate;
  double mean = 0.0, std = 0.0;  // over the runs with status ok, coordinate units
  int runs = 0, failed = 0;
};

struct BudgetResult {
  std::vector<std::string> sources;  // the sources studied, in ErrorSources() order
  std::vector<BudgetRow> rows;
};

// Throws ConfigError (a source the config does not have, an unknown one, none at all).
BudgetResult RunBudget(const ExperimentConfig& config, const SourceMap& source,
                       const BudgetOptions& options);

std::string BudgetCsv(const BudgetResult& result);       // variant,sources,load_kg,...
std::string BudgetMarkdown(const BudgetResult& result);  // errors in the coordinate's unit

struct BudgetCommand {
  std::string config;
  std::string sources;  // comma-separated
  BudgetOptions options;
  std::string output;  // folder (default out/budget_<name>)
  bool overwrite = false;
  bool plot = true;  // budget.png through plot.py
};
// 0 ok, 2 bad input (nothing written), 1 a run failed or the files could not be written.
int RunBudgetCommand(const BudgetCommand& command, std::ostream& out, std::ostream& err);

}  // namespace passivearm::experiments
