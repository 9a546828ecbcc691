// One full control step (model terms M and b, J and J̇q̇, eq. 13-15 with PID, torque limits)
// for the paper's arm and for planar chains of 3, 4 and 7 joints; the same step with the
// recursive eq. 14 (algorithm: recursive) for the paper's arm and alternating chains n = 4..8.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/recursive_operational.hpp"
#ifdef PASSIVEARM_WITH_MUJOCO
#include <chrono>

#include "mujoco_arm.hpp"
#endif

namespace passivearm {
namespace {

std::shared_ptr<const Reference> StepReference(int r) {
  std::vector<std::shared_ptr<const ScalarProfile>> p;
  for (int k = 0; k < r; ++k) p.push_back(std::make_shared<StepProfile>(0.0, 0.05, 0.0));
  return std::make_shared<Reference>(p);
}

// With `algorithm` kRecursive and `measure` false, singularity_threshold 0 skips the measure.
void RunSteps(benchmark::State& state, const Model& model, const std::vector<std::string>& ctrl,
              const OperationalCoordinates* coordinates = nullptr,
              OperationalAlgorithm algorithm = OperationalAlgorithm::kDense, bool measure = true) {
  OperationalController::Options o;
  o.controlled = ctrl;
  o.algorithm = algorithm;
  if (!measure) o.singularity_threshold = 0.0;
  o.torque_limit = {50.0};
  // The state stands still while the step reference waits: bound the integral term so that a
  // long run does not wind it up into the divergence check.
  o.integral_limit = 1.0;
  OperationalController law(model,
                            coordinates ? *coordinates : OperationalCoordinates::Cartesian(model),
                            o, StepReference(static_cast<int>(ctrl.size())));
  const int n = model.dof();
  // A fixed, well-conditioned state: the first seeded draw that the law accepts.
  Random rng(3);
  Vector q(n), qd(n), zero = Vector::Zero(static_cast<int>(ctrl.size()));
  int attempts = 0;
  ControlStatus status;
  do {
    for (int i = 0; i < n; ++i) {
      q[i] = rng.Uniform(-2.0, 2.0);
      qd[i] = rng.Uniform(-0.5, 0.5);
    }
    // Accepted at rest and for the first step of the reference (a large command near a
    // singularity trips the divergence check).
    status = law.Compute(q, qd, zero, zero, zero, 0.0).status;
    if (status == ControlStatus::kOk) {
      law.Reset();
      status = law.Step(0.002, q, qd, 0).status;
    }
  } while (status != ControlStatus::kOk && ++attempts < 10000);
  if (status != ControlStatus::kOk) {
    state.SkipWithError(law.Compute(q, qd, zero, zero, zero, 0.0).refusal);
    return;
  }
  law.Reset();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.002;
    const ControlOutput& out = law.Step(t, q, qd, 0);
    benchmark::DoNotOptimize(out.tau.data());
    if (out.status != ControlStatus::kOk) {
      state.SkipWithError(out.refusal);
      break;
    }
  }
}

// Alternating chain of n joints (active, passive, active, ...) and its controlled set.
Model AlternatingChain(int n) {
  std::vector<bool> active(n);
  for (int i = 0; i < n; ++i) active[i] = i % 2 == 0;
  return Model::FromDescription(UniformChain(active));
}
// x, y and the angles of joints 3..n: square, and J invertible where the first two links are
// not stretched out.
OperationalCoordinates AlternatingCoordinates(const Model& model) {
  std::vector<Coordinate> c = {Coordinate::TipX(), Coordinate::TipY()};
  for (int j = 2; j < model.dof(); ++j) c.push_back(Coordinate::Joint(j));
  return OperationalCoordinates(model, c);
}
std::vector<std::string> AlternatingControlled(int n) {
  std::vector<std::string> c = {"x", "y"};
  const int r = (n + 1) / 2;
  for (int i = 2; static_cast<int>(c.size()) < r; i += 2) c.push_back("q" + std::to_string(i + 1));
  c.resize(r);
  return c;
}

#ifdef PASSIVEARM_WITH_MUJOCO
double MujocoAlternatingNanoseconds(int n, double* torque_difference) {
  const Model model = AlternatingChain(n);
  const OperationalCoordinates set = AlternatingCoordinates(model);
  const std::vector<std::string> names = AlternatingControlled(n);
  const int r = static_cast<int>(names.size());
  RecursiveOperationalData data(model, set, CoordinateIndices(set, names, r, "controlled"));
  std::vector<int> controlled;
  for (const std::string& c : names)
    controlled.push_back(c == "x" ? -1 : c == "y" ? -2 : JointNumber(c) - 1);
  std::vector<bool> active(n);
  for (int i = 0; i < n; ++i) active[i] = model.is_active(i);
  bench::MujocoChain peer(active, controlled);
  Random rng(3);
  Vector q(n), qd(n), a(r);
  a.setConstant(0.1);
  do {
    for (int i = 0; i < n; ++i) {
      q[i] = rng.Uniform(-2.0, 2.0);
      qd[i] = rng.Uniform(-0.5, 0.5);
    }
  } while (SolveOperationalTorques(model, q, qd, a, 0, &data) != RecursiveStatus::kOk);
  peer.SetState(q.data(), qd.data());
  double tau[kMaxJoints];
  peer.Law(a.data(), tau);
  double largest = 0.0, difference = 0.0;
  for (int k = 0; k < r; ++k) {
    const double ours = data.tau[model.active_joints()[k]];
    largest = std::max(largest, std::abs(ours));
    difference = std::max(difference, std::abs(ours - tau[k]));
  }
  *torque_difference = difference / largest;
  double times[5];
  for (double& t : times) {
    constexpr int kCalls = 5000;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kCalls; ++k) peer.Law(a.data(), tau);
    benchmark::DoNotOptimize(tau[0]);
    t = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
        kCalls;
  }
  std::sort(times, times + 5);
  return times[2];
}

// Nanoseconds per call of the MuJoCo user's eq. 14 (mujoco_arm.hpp) at a fixed state, median
// of 5 timed batches.
double MujocoLawNanoseconds() {
  bench::MujocoArm arm;
  arm.Reset();
  arm.data()->qvel[0] = 0.3;
  arm.data()->qvel[1] = -0.2;
  double best[5];
  volatile double sink = 0.0;
  for (double& b : best) {
    constexpr int kCalls = 20000;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kCalls; ++k) sink = sink + arm.Law(0.1);
    b = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
        kCalls;
  }
  std::sort(best, best + 5);
  return best[2];
}

// The MuJoCo user's eq. 14 for the alternating chain of n joints (mujoco_arm.hpp) at the first
// seeded state where the recursion solves: its nanoseconds per call (median of 5 batches), and
// the largest difference of its torques from the recursion's, relative to the largest torque.
double MujocoAlternatingNanoseconds(int n, double* torque_difference);

void BM_MujocoLawPaperArm(benchmark::State& state) {
  bench::MujocoArm arm;
  arm.Reset();
  arm.data()->qvel[0] = 0.3;
  arm.data()->qvel[1] = -0.2;
  for (auto _ : state) benchmark::DoNotOptimize(arm.Law(0.1));
}
BENCHMARK(BM_MujocoLawPaperArm);
#endif

void BM_ControlStepPaperArm(benchmark::State& state) {
#ifdef PASSIVEARM_WITH_MUJOCO
  const double peer = MujocoLawNanoseconds();
  const auto start = std::chrono::steady_clock::now();
#endif
  RunSteps(state, Model::FromDescription(PaperArm()), {"y"});
#ifdef PASSIVEARM_WITH_MUJOCO
  // The peer's time over ours (ours includes the state search before the loop: a lower bound).
  const double ours =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
      static_cast<double>(state.iterations());
  state.counters["mujoco_over_ours"] = peer / ours;
#endif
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

// The alternating chain of state.range(0) joints (joint 1 active, r = ceil(n / 2), controlled
// x, y and then the active joints' angles from the second one on; not theta: with the last
// joint passive, x, y and theta together are structurally singular), with the dense law or the
// recursion (with its coupling measure, or without).
enum class Alternating { kDenseStep, kRecursive, kRecursiveWithoutMeasure };
void RunAlternating(benchmark::State& state, Alternating what) {
  const int n = static_cast<int>(state.range(0));
  const Model model = AlternatingChain(n);
  const OperationalCoordinates coordinates = AlternatingCoordinates(model);
  RunSteps(state, model, AlternatingControlled(n), &coordinates,
           what == Alternating::kDenseStep ? OperationalAlgorithm::kDense
                                           : OperationalAlgorithm::kRecursive,
           what != Alternating::kRecursiveWithoutMeasure);
}

void BM_ControlStepAlternating(benchmark::State& state) {
  RunAlternating(state, Alternating::kDenseStep);
}
void BM_ControlStepRecursivePaperArm(benchmark::State& state) {
  RunSteps(state, Model::FromDescription(PaperArm()), {"y"}, nullptr,
           OperationalAlgorithm::kRecursive);
}
void BM_ControlStepRecursiveWithoutMeasurePaperArm(benchmark::State& state) {
  RunSteps(state, Model::FromDescription(PaperArm()), {"y"}, nullptr,
           OperationalAlgorithm::kRecursive, false);
}
// The recursive rows, with the MuJoCo user's law at the same chain timed first in the same
// process: its ns per call, its time over ours (ours includes the state search before the
// loop: a lower bound) and its torques' difference from the recursion's.
void RunRecursiveAgainstPeer(benchmark::State& state, Alternating what) {
#ifdef PASSIVEARM_WITH_MUJOCO
  double difference = 0.0;
  const double peer = MujocoAlternatingNanoseconds(static_cast<int>(state.range(0)), &difference);
  const auto start = std::chrono::steady_clock::now();
#endif
  RunAlternating(state, what);
#ifdef PASSIVEARM_WITH_MUJOCO
  const double ours =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
      static_cast<double>(state.iterations());
  state.counters["mujoco_ns"] = peer;
  state.counters["mujoco_over_ours"] = peer / ours;
  state.counters["peer_torque_difference"] = difference;
#endif
}
void BM_ControlStepRecursiveAlternating(benchmark::State& state) {
  RunRecursiveAgainstPeer(state, Alternating::kRecursive);
}
void BM_ControlStepRecursiveWithoutMeasureAlternating(benchmark::State& state) {
  RunRecursiveAgainstPeer(state, Alternating::kRecursiveWithoutMeasure);
}

BENCHMARK(BM_ControlStepPaperArm);
BENCHMARK(BM_ControlStepChain3);
BENCHMARK(BM_ControlStepChain4);
BENCHMARK(BM_ControlStepChain7);
BENCHMARK(BM_ControlStepAlternating)->DenseRange(4, 8);
BENCHMARK(BM_ControlStepRecursivePaperArm);
BENCHMARK(BM_ControlStepRecursiveWithoutMeasurePaperArm);
BENCHMARK(BM_ControlStepRecursiveAlternating)->DenseRange(4, 8);
BENCHMARK(BM_ControlStepRecursiveWithoutMeasureAlternating)->DenseRange(4, 8);

}  // namespace
}  // namespace passivearm

BENCHMARK_MAIN();
