// Fuzz target: an experiment config as YAML text, loaded and built into an experiment (models,
// laws, brake schedule, sensors: every check a run makes before its first sample).
#include "fuzz_support.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const experiments::LoadedConfig lc =
        experiments::LoadExperimentText(text, "fuzz.yaml", fuzz::WorkDir().string());
    experiments::Experiment experiment(lc.config, lc.source);
  });
}
