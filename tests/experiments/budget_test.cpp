// The error budget: its variants, the all-off variant against the shipped ideal runs (configs
// nobody here derived from the budget), and bad input refused before any run.
#include "passivearm/experiments/budget.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

std::string ConfigPath(const std::string& name) {
  return DefaultConfigsDir() + "/" + name + ".yaml";
}

double SteadyStateError(const std::string& name) {
  const LoadedConfig lc = LoadExperimentFile(ConfigPath(name));
  return SimulateExperiment(lc.config, lc.source, false).metrics.steady_state_error_true[0];
}

const BudgetRow& Row(const BudgetResult& r, const std::string& variant, double load) {
  for (const BudgetRow& row : r.rows)
    if (row.variant == variant && row.load == load) return row;
  ADD_FAILURE() << "no row " << variant << " at " << load;
  return r.rows.front();
}

TEST(Budget, EverySourceOffIsTheIdealRunAndTheLoadIsTheTipLoadRun) {
  const LoadedConfig lc = LoadExperimentFile(ConfigPath("fig5a_realistic"));
  BudgetOptions o;
  o.seeds = 2;
  const BudgetResult r = RunBudget(lc.config, lc.source, o);
  // The config's sources: encoders, filtered-difference velocity, DAC, unmodelled friction;
  // none, each alone, all, all but each; two loads.
  EXPECT_EQ(r.sources,
            (std::vector<std::string>{"encoders", "velocity_estimate", "dac", "friction"}));
  EXPECT_EQ(r.rows.size(), (1u + 4u + 1u + 4u) * 2u);
  // fig5a_ideal and fig5a_tipload are the same step with no error source (with 0.5 kg at the
  // plant's tip), on the same integrator: the all-off variant must be them, to the bit.
  EXPECT_EQ(Row(r, "none", 0.0).mean, SteadyStateError("fig5a_ideal"));
  EXPECT_EQ(Row(r, "none", 0.5).mean, SteadyStateError("fig5a_tipload"));
  // With every source on it is the config itself.
  EXPECT_EQ(Row(r, "all", 0.0).mean, SteadyStateError("fig5a_realistic"));
  for (const BudgetRow& row : r.rows) {
    EXPECT_EQ(row.runs, 2) << row.variant;
    EXPECT_EQ(row.failed, 0) << row.variant;
    EXPECT_EQ(row.std, 0.0) << row.variant;  // no random source: every seed is the same run
  }
  // The CSV has a line per row and names the sources on.
  const std::string csv = BudgetCsv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(r.rows.size()) + 1);
  EXPECT_NE(csv.find("all but dac,encoders+velocity_estimate+friction,"), std::string::npos);
}

TEST(Budget, StictionCarriesItsSlidingLevel) {
  // In fig5a_stiction both joints stick: their plant.coulomb is the stiction's sliding level,
  // so there is no separate friction source, and "only stiction" keeps it.
  const LoadedConfig lc = LoadExperimentFile(ConfigPath("fig5a_stiction"));
  BudgetOptions o;
  o.seeds = 1;
  o.load = 0.0;
  const BudgetResult r = RunBudget(lc.config, lc.source, o);
  EXPECT_EQ(r.sources,
            (std::vector<std::string>{"encoders", "velocity_estimate", "dac", "stiction"}));
  EXPECT_EQ(Row(r, "all", 0.0).mean, SteadyStateError("fig5a_stiction"));
  EXPECT_GT(Row(r, "only stiction", 0.0).mean, 10.0 * Row(r, "none", 0.0).mean);
}

TEST(Budget, AGearWithPlayIsOneSourceCarryingItsSpring) {
  // fig5a_ideal with a compliant gear: compliance is a source; add play and the gear becomes
  // the backlash source (no variant may keep play without its spring), and switching it off
  // gives back the ideal run to the bit.
  LoadedConfig lc = LoadExperimentFile(ConfigPath("fig5a_ideal"));
  lc.config.duration = 1.0;
  lc.config.actuator.dynamics.gear_stiffness = {5000.0};
  lc.config.actuator.dynamics.gear_damping = {5.0};
  BudgetOptions o;
  o.seeds = 1;
  o.load = 0.0;
  BudgetResult r = RunBudget(lc.config, lc.source, o);
  EXPECT_EQ(r.sources, (std::vector<std::string>{"compliance"}));
  lc.config.actuator.dynamics.backlash = {0.002};
  r = RunBudget(lc.config, lc.source, o);
  ASSERT_EQ(r.sources, (std::vector<std::string>{"backlash"}));
  for (const BudgetRow& row : r.rows) EXPECT_EQ(row.failed, 0) << row.variant;
  LoadedConfig ideal = LoadExperimentFile(ConfigPath("fig5a_ideal"));
  ideal.config.duration = 1.0;
  const double none =
      SimulateExperiment(ideal.config, ideal.source, false).metrics.steady_state_error_true[0];
  EXPECT_EQ(Row(r, "none", 0.0).mean, none);
  EXPECT_NE(Row(r, "only backlash", 0.0).mean, none);
}

TEST(Budget, NoiseMakesTheSeedsDiffer) {
  LoadedConfig lc = LoadExperimentFile(ConfigPath("fig5a_realistic"));
  lc.config.actuator.options.noise = {0.05};
  lc.config.duration = 1.0;
  BudgetOptions o;
  o.seeds = 3;
  o.load = 0.0;
  o.sources = {"torque_noise"};
  const BudgetResult r = RunBudget(lc.config, lc.source, o);
  ASSERT_EQ(r.rows.size(), 2u);  // none, only torque_noise; one load
  EXPECT_EQ(Row(r, "none", 0.0).std, 0.0);
  EXPECT_GT(Row(r, "only torque_noise", 0.0).std, 0.0);
}

TEST(Budget, BadInputIsRefusedBeforeAnyRun) {
  const fs::path dir = passivearm::testing::ScratchPath("budget");
  BudgetCommand cmd;
  cmd.config = ConfigPath("fig5a_realistic");
  cmd.output = dir.string();
  cmd.plot = false;
  cmd.options.seeds = 1;
  std::ostringstream out, err;
  cmd.sources = "stiction";  // not in fig5a_realistic
  EXPECT_EQ(RunBudgetCommand(cmd, out, err), 2);
  EXPECT_NE(err.str().find("--sources: expected sources the config has (encoders, "
                           "velocity_estimate, dac, friction), got 'stiction'"),
            std::string::npos)
      << err.str();
  cmd.sources = "";
  cmd.config = ConfigPath("fig5a_ideal");
  EXPECT_EQ(RunBudgetCommand(cmd, out, err), 2);
  EXPECT_NE(err.str().find("config: expected a config with at least one error source"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "budget.csv"));
  cmd.config = ConfigPath("fig5a_realistic");
  cmd.options.seeds = 0;
  EXPECT_EQ(RunBudgetCommand(cmd, out, err), 2);
  EXPECT_NE(err.str().find("--seeds"), std::string::npos);
  // An existing file is refused without --overwrite, and left as it was.
  fs::create_directories(dir);
  std::ofstream(dir / "budget.md") << "mine";
  cmd.options.seeds = 1;
  EXPECT_EQ(RunBudgetCommand(cmd, out, err), 2);
  std::ifstream in(dir / "budget.md");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "mine");
  cmd.overwrite = true;
  EXPECT_EQ(RunBudgetCommand(cmd, out, err), 0) << err.str();
  EXPECT_TRUE(fs::exists(dir / "budget.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace passivearm::experiments
