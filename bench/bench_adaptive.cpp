// One estimator update for the paper's arm: the filtered momentum rows (regressors Y_p, Y_w,
// their projection onto π, the filters) plus the update of the estimate (RLS or gradient), for
// π = (m2, J_M, D1); and, for reference, the whole adaptive control step (update + θ̂ into the
// operational law + the law's step). Every row reports x_law: its time over the step of the same
// operational law with a fixed model, from batches timed back to back (paired_timing.hpp).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "paired_timing.hpp"
#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/adaptive/gradient_estimator.hpp"
#include "passivearm/adaptive/recursive_least_squares.hpp"
#include "passivearm/control/operational_controller.hpp"

namespace passivearm::adaptive {
namespace {

struct Setup {
  Model model = Model::FromDescription(PaperArm());
  Parametrization rod = RodStructuredSet(model);
  Eigen::VectorXd values = RodParametersOf(PaperArm());
  Parametrization set = SelectParameters(rod, values, {"m2", "JM1", "D1"});
  ParamVector start;
  ParameterBounds bounds;
  // A moving arm: 1000 samples of a smooth motion, replayed in a loop.
  std::vector<Vector> q, qd, tau;
  Setup() {
    start.resize(3);
    for (int k = 0; k < 3; ++k) start[k] = 1.3 * values[rod.IndexOf(set.names[k])];
    bounds = DefaultBounds(set, start, rod.names, values);
    for (int k = 0; k < 1000; ++k) {
      const double t = 0.002 * k;
      Vector a(2), b(2), u(2);
      a << 0.3 * std::sin(3 * t), 1.5 + 0.2 * std::sin(5 * t);
      b << 0.9 * std::cos(3 * t), 1.0 * std::cos(5 * t);
      u << std::sin(2 * t), 0.0;
      q.push_back(a);
      qd.push_back(b);
      tau.push_back(u);
    }
  }
};

std::shared_ptr<Reference> Sinusoid() {
  return std::make_shared<Reference>(std::vector<std::shared_ptr<const ScalarProfile>>{
      std::make_shared<SinusoidProfile>(0.0, 0.05, 0.5, 0.0)});
}

std::unique_ptr<OperationalController> Law(const Setup& s) {
  return std::make_unique<OperationalController>(s.model,
                                                 OperationalCoordinates::Cartesian(s.model),
                                                 OperationalController::Options{}, Sinusoid());
}

// x_law of `step` (one call: one of the row's steps, over the Setup's samples): 9 pairs of
// 1000 calls each against the fixed-model law stepped through the same samples.
template <typename Step>
void ReportLaw(benchmark::State& state, const Setup& s, Step&& step) {
  std::unique_ptr<OperationalController> law = Law(s);
  int k = 0;
  double t = 0.0;
  const auto ours = [&] {
    for (int i = 0; i < 1000; ++i) step();
  };
  const auto peer = [&] {
    for (int i = 0; i < 1000; ++i) {
      t += 0.002;
      benchmark::DoNotOptimize(law->Step(t, s.q[k], s.qd[k], 0).tau.data());
      k = (k + 1) % 1000;
    }
  };
  state.counters["x_law"] = 1.0 / bench::TimePairs(9, ours, peer).ratio;
}

template <typename Make>
void EstimatorUpdate(benchmark::State& state, Make make) {
  const Setup s;
  FilteredRegression rows(s.model, s.set, {});
  std::unique_ptr<Estimator> est = make(s);
  int k = 0;
  double t = 0.0;
  const auto step = [&] {
    t += 0.002;
    if (rows.Update(t, s.q[k], s.qd[k], s.tau[k], est->estimate()))
      est->Update(rows.phi(), rows.y(), 0b11, 0.002);
    benchmark::DoNotOptimize(est->estimate().data());
    k = (k + 1) % 1000;
  };
  for (auto _ : state) step();
  ReportLaw(state, s, step);
}

void BM_EstimatorUpdateRlsPaperArm(benchmark::State& state) {
  EstimatorUpdate(state, [](const Setup& s) -> std::unique_ptr<Estimator> {
    return std::make_unique<RecursiveLeastSquares>(s.start, s.bounds,
                                                   RecursiveLeastSquares::Options{});
  });
}
void BM_EstimatorUpdateGradientPaperArm(benchmark::State& state) {
  EstimatorUpdate(state, [](const Setup& s) -> std::unique_ptr<Estimator> {
    return std::make_unique<GradientEstimator>(s.start, s.bounds, GradientEstimator::Options{},
                                               0.002);
  });
}

void BM_AdaptiveControlStepPaperArm(benchmark::State& state) {
  const Setup s;
  Eigen::VectorXd start = s.start;
  AdaptiveController c(
      s.model, s.set, start, Law(s),
      std::make_unique<RecursiveLeastSquares>(s.start, s.bounds, RecursiveLeastSquares::Options{}),
      FilteredRegression::Options{}, AdaptiveController::Options{});
  int k = 0;
  double t = 0.0;
  const auto step = [&] {
    t += 0.002;
    benchmark::DoNotOptimize(c.Step(t, s.q[k], s.qd[k], 0).tau.data());
    k = (k + 1) % 1000;
  };
  for (auto _ : state) step();
  ReportLaw(state, s, step);
}

BENCHMARK(BM_EstimatorUpdateRlsPaperArm);
BENCHMARK(BM_EstimatorUpdateGradientPaperArm);
BENCHMARK(BM_AdaptiveControlStepPaperArm);

}  // namespace
}  // namespace passivearm::adaptive

BENCHMARK_MAIN();
