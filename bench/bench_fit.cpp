// Identification on a 10 s log at 2 ms (5001 samples, the excite_ideal config): the
// equation-error fit (filtering, regressor rows, Ceres, covariance) and the output-error fit
// (multiple shooting from the equation-error estimate).
#include <benchmark/benchmark.h>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/identification/output_error.hpp"

namespace passivearm::identification {
namespace {

std::vector<IdentificationLog> Log() {
  const experiments::LoadedConfig lc =
      experiments::LoadExperimentFile(experiments::DefaultConfigsDir() + "/excite_ideal.yaml");
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  e.Run(rec);
  return {experiments::ToIdentificationLog(rec, "excite_ideal")};
}

void BM_EquationError10s(benchmark::State& state) {
  const auto logs = Log();
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization set = RodStructuredSet(model);
  const Eigen::VectorXd values = RodParametersOf(PaperArm());
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  for (auto _ : state) {
    const FitResult r = FitEquationError(model, set, values, logs, o);
    benchmark::DoNotOptimize(r.estimate.data());
  }
}

void BM_OutputError10s(benchmark::State& state) {
  const auto logs = Log();
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization set = RodStructuredSet(model);
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const FitResult ee = FitEquationError(model, set, RodParametersOf(PaperArm()), logs, o);
  for (auto _ : state) {
    const FitResult r = FitOutputError(model, set, ee.full, logs, o, OutputErrorOptions{});
    benchmark::DoNotOptimize(r.estimate.data());
  }
}

BENCHMARK(BM_EquationError10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutputError10s)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace passivearm::identification

BENCHMARK_MAIN();
