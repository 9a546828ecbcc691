// Fuzz target: a model file (robot section on its own, as `passivearm fit` writes one), read
// directly and through a config that names it as robot.model_file.
#include "fuzz_support.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  const std::string model = fuzz::WriteInput(data, size, "model.yaml");
  fuzz::ExpectOnlyDocumentedErrors([&] { experiments::LoadRobotFile(model); });
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const std::string config =
        "name: fuzz\nrobot: {model_file: model.yaml}\ncontroller: {controlled: [y]}\n"
        "reference:\n  - {type: step, final: 0.05}\ninitial: {tip: [0.4, 0.0]}\n"
        "duration: 0.1\n";
    const experiments::LoadedConfig lc =
        experiments::LoadExperimentText(config, "fuzz.yaml", fuzz::WorkDir().string());
    experiments::Experiment experiment(lc.config, lc.source);
  });
}
