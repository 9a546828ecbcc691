// Logs from the framework's own simulator, for identification tests.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/reproduce.hpp"

namespace passivearm::testing {

// Runs a shipped config (after `edit`, if given) and returns its log as identification sees it.
inline identification::IdentificationLog SimulatedLog(
    const std::string& name, const std::function<void(experiments::ExperimentConfig&)>& edit = {}) {
  experiments::LoadedConfig lc =
      experiments::LoadExperimentFile(experiments::DefaultConfigsDir() + "/" + name + ".yaml");
  if (edit) edit(lc.config);
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  EXPECT_EQ(e.Run(rec).status, RunStatus::kOk);
  return experiments::ToIdentificationLog(rec, name);
}

}  // namespace passivearm::testing
