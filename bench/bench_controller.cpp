// One full control step (model terms M and b, J and J̇q̇, eq. 13-15 with PID, torque limits)
// for the paper's arm and for planar chains of 3, 4 and 7 joints.
#include <benchmark/benchmark.h>

#include <memory>

#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/random.hpp"

namespace passivearm {
namespace {

std::shared_ptr<const Reference> StepReference(int r) {
  std::vector<std::shared_ptr<const ScalarProfile>> p;
  for (int k = 0; k < r; ++k) p.push_back(std::make_shared<StepProfile>(0.0, 0.05, 0.0));
  return std::make_shared<Reference>(p);
}

void RunSteps(benchmark::State& state, const Model& model, const std::vector<std::string>& ctrl) {
  OperationalController::Options o;
  o.controlled = ctrl;
  o.torque_limit = {50.0};
  OperationalController law(model, OperationalCoordinates::Cartesian(model), o,
                            StepReference(static_cast<int>(ctrl.size())));
  const int n = model.dof();
  // A fixed, well-conditioned state: the first seeded draw that the law accepts.
  Random rng(3);
  Vector q(n), qd(n), zero = Vector::Zero(static_cast<int>(ctrl.size()));
  do {
    for (int i = 0; i < n; ++i) {
      q[i] = rng.Uniform(-2.0, 2.0);
      qd[i] = rng.Uniform(-0.5, 0.5);
    }
  } while (law.Compute(q, qd, zero, zero, zero, 0.0).status != ControlStatus::kOk);
  law.Reset();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.002;
    const ControlOutput& out = law.Step(t, q, qd, 0);
    benchmark::DoNotOptimize(out.tau.data());
    if (out.status != ControlStatus::kOk) state.SkipWithError("control step refused");
  }
}

void BM_ControlStepPaperArm(benchmark::State& state) {
  RunSteps(state, Model::FromDescription(PaperArm()), {"y"});
}
void BM_ControlStepChain3(benchmark::State& state) {  // 2 active, 1 passive
  RunSteps(state, Model::FromDescription(UniformChain({true, true, false})), {"x", "y"});
}
void BM_ControlStepChain4(benchmark::State& state) {  // 2 active, 2 passive
  RunSteps(state, Model::FromDescription(UniformChain({true, false, true, false})), {"x", "y"});
}
void BM_ControlStepChain7(benchmark::State& state) {  // 4 active, 3 passive
  RunSteps(state,
           Model::FromDescription(UniformChain({true, false, true, false, true, false, true})),
           {"x", "y", "theta", "q1"});
}

BENCHMARK(BM_ControlStepPaperArm);
BENCHMARK(BM_ControlStepChain3);
BENCHMARK(BM_ControlStepChain4);
BENCHMARK(BM_ControlStepChain7);

}  // namespace
}  // namespace passivearm

BENCHMARK_MAIN();
