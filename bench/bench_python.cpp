// The cost of stepping a law from Python: the fig5a_ideal controller (the config's supervisor and
// operational law) stepped from C++, and the same from a Python loop in an embedded interpreter
// through the passivearm module (target: at most 2 µs more per step). The Python row reports
// x_cpp, its time per step over the C++ step's, from batches timed back to back.
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include <filesystem>

#include "paired_timing.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"

namespace py = pybind11;

namespace passivearm::experiments {
namespace {

std::string Config() { return DefaultConfigsDir() + "/fig5a_ideal.yaml"; }

// The config's law stepped from C++ at the plant's start, the time running over 3 s and back.
class CppSteps {
 public:
  CppSteps() : lc_(LoadExperimentFile(Config())), e_(lc_.config, lc_.source) {
    law_ = e_.MakeSupervisor();
    q_ = e_.plant().q();
    qd_ = e_.plant().qd();
  }
  void Step() {
    benchmark::DoNotOptimize(law_->Step(t_, q_, qd_, 0).tau.data());
    t_ = t_ < 3.0 ? t_ + 0.002 : 0.0;
  }

 private:
  LoadedConfig lc_;
  Experiment e_;
  std::unique_ptr<Supervisor> law_;
  Vector q_, qd_;
  double t_ = 0.0;
};

void BM_ControllerStepFromCpp(benchmark::State& state) {
  CppSteps steps;
  for (auto _ : state) steps.Step();
}

void BM_ControllerStepFromPython(benchmark::State& state) {
  py::module_::import("sys").attr("path").attr("insert")(0, PASSIVEARM_PYTHON_BUILD_DIR);
  py::dict scope;
  scope["config"] = Config();
  py::exec(R"(
import time
import numpy as np
import passivearm as pa
e = pa.experiment(config)
law = e.controller()
plant = e.plant()
q, qd = plant.q, plant.qd
def steps(count):
    t = 0.0
    start = time.perf_counter()
    for k in range(count):
        law.step(t, q, qd, [])
        t = t + 0.002 if t < 3.0 else 0.0
    return time.perf_counter() - start
)",
           scope);
  const py::object steps = scope["steps"];
  // One iteration is a batch of steps timed inside Python; the counter is the time per step.
  const int batch = 1000;
  for (auto _ : state) state.SetIterationTime(steps(batch).cast<double>());
  state.counters["per_step"] = benchmark::Counter(
      batch, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  CppSteps cpp;
  state.counters["x_cpp"] = 1.0 / bench::TimePairs(
                                      9, [&] { steps(batch); },
                                      [&] {
                                        for (int k = 0; k < batch; ++k) cpp.Step();
                                      })
                                      .ratio;
}

BENCHMARK(BM_ControllerStepFromCpp)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ControllerStepFromPython)->Unit(benchmark::kMicrosecond)->UseManualTime();

}  // namespace
}  // namespace passivearm::experiments

int main(int argc, char** argv) {
  py::scoped_interpreter python;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
