// One full control step (model terms M and b, J and J̇q̇, eq. 13-15 with PID, torque limits)
// for the paper's arm and for planar chains of 3, 4 and 7 joints; the same step with the
// recursive eq. 14 (algorithm: recursive) for the paper's arm and alternating chains n = 4..8.
// Every row reports its ratio to the MuJoCo and the KDL user's law (the recursive paper-arm
// rows also to the dense law), from batches timed back to back.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>

#include "paired_timing.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/recursive_operational.hpp"
#ifdef PASSIVEARM_WITH_MUJOCO
#include "mujoco_arm.hpp"
#endif
#ifdef PASSIVEARM_WITH_KDL
#include "closed_form_arm.hpp"
#include "kdl_law.hpp"  // tests/support
#endif

namespace passivearm {
namespace {

std::shared_ptr<const Reference> StepReference(int r) {
  std::vector<std::shared_ptr<const ScalarProfile>> p;
  for (int k = 0; k < r; ++k) p.push_back(std::make_shared<StepProfile>(0.0, 0.05, 0.0));
  return std::make_shared<Reference>(p);
}

// A law ready to step at a fixed, well-conditioned state: the first seeded draw that it
// accepts at rest and for the first step of the reference (a large command near a singularity
// trips the divergence check). With `algorithm` kRecursive and `measure` false,
// singularity_threshold 0 skips the measure.
struct SteppedLaw {
  std::unique_ptr<OperationalController> law;
  Vector q, qd;
  double t = 0.0;
  std::string refusal;  // empty when ready

  // One control step; false (and `refusal` set) if the law refused it.
  bool Step() {
    t += 0.002;
    const ControlOutput& out = law->Step(t, q, qd, 0);
    benchmark::DoNotOptimize(out.tau.data());
    if (out.status == ControlStatus::kOk) return true;
    refusal = out.refusal;
    return false;
  }
};

SteppedLaw ReadyLaw(const Model& model, const std::vector<std::string>& ctrl,
                    const OperationalCoordinates* coordinates = nullptr,
                    OperationalAlgorithm algorithm = OperationalAlgorithm::kDense,
                    bool measure = true) {
  OperationalController::Options o;
  o.controlled = ctrl;
  o.algorithm = algorithm;
  if (!measure) o.singularity_threshold = 0.0;
  o.torque_limit = {50.0};
  // The state stands still while the step reference waits: bound the integral term so that a
  // long run does not wind it up into the divergence check.
  o.integral_limit = 1.0;
  SteppedLaw s;
  s.law = std::make_unique<OperationalController>(
      model, coordinates ? *coordinates : OperationalCoordinates::Cartesian(model), o,
      StepReference(static_cast<int>(ctrl.size())));
  OperationalController& law = *s.law;
  const int n = model.dof();
  Random rng(3);
  s.q.resize(n);
  s.qd.resize(n);
  const Vector zero = Vector::Zero(static_cast<int>(ctrl.size()));
  int attempts = 0;
  ControlStatus status;
  do {
    for (int i = 0; i < n; ++i) {
      s.q[i] = rng.Uniform(-2.0, 2.0);
      s.qd[i] = rng.Uniform(-0.5, 0.5);
    }
    status = law.Compute(s.q, s.qd, zero, zero, zero, 0.0).status;
    if (status == ControlStatus::kOk) {
      law.Reset();
      status = law.Step(0.002, s.q, s.qd, 0).status;
    }
  } while (status != ControlStatus::kOk && ++attempts < 10000);
  if (status != ControlStatus::kOk)
    s.refusal = law.Compute(s.q, s.qd, zero, zero, zero, 0.0).refusal;
  law.Reset();
  return s;
}

void Loop(benchmark::State& state, SteppedLaw& s) {
  if (!s.refusal.empty()) {
    state.SkipWithError(s.refusal.c_str());
    return;
  }
  for (auto _ : state) {
    if (!s.Step()) {
      state.SkipWithError(s.refusal.c_str());
      break;
    }
  }
}

// The time of `other` over the time of `ours`, batches of `calls` calls each, as the median of 9
// pairs timed back to back (paired_timing.hpp); the median ns per call of each through the
// pointers.
template <typename Ours, typename Other>
double PairedRatio(int calls, Ours&& ours, Other&& other, double* ours_ns, double* other_ns) {
  const auto batch = [calls](auto& work) {
    return [&work, calls] {
      for (int k = 0; k < calls; ++k) work();
    };
  };
  const bench::PairedTimes t = bench::TimePairs(9, batch(ours), batch(other));
  *ours_ns = t.ours * 1e9 / calls;
  *other_ns = t.peer * 1e9 / calls;
  return t.ratio;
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

constexpr int kBatch = 2000;  // calls per timed batch of a paired ratio

#if defined(PASSIVEARM_WITH_MUJOCO) || defined(PASSIVEARM_WITH_KDL)
// A chain of uniform rods (UniformChain's, which the peers build too) with `names` controlled
// among `set`, at the first seeded state where the recursion solves, with commanded
// accelerations a = 0.1, in the peers' terms (controlled: -1 x, -2 y, -3 θ, j joint j), and the
// recursion's torques there.
struct PeerCase {
  std::vector<bool> active;
  std::vector<int> controlled;
  Vector q, qd, a, tau;  // tau: the active joints', in joint order

  PeerCase(const Model& model, const OperationalCoordinates& set,
           const std::vector<std::string>& names)
      : q(model.dof()), qd(model.dof()) {
    const int n = model.dof(), r = static_cast<int>(names.size());
    RecursiveOperationalData data(model, set, CoordinateIndices(set, names, r, "controlled"));
    for (const std::string& c : names)
      controlled.push_back(c == "x" ? -1 : c == "y" ? -2 : c == "theta" ? -3 : JointNumber(c) - 1);
    for (int i = 0; i < n; ++i) active.push_back(model.is_active(i));
    Random rng(3);
    a.setConstant(r, 0.1);
    do {
      for (int i = 0; i < n; ++i) {
        q[i] = rng.Uniform(-2.0, 2.0);
        qd[i] = rng.Uniform(-0.5, 0.5);
      }
    } while (SolveOperationalTorques(model, q, qd, a, 0, &data) != RecursiveStatus::kOk);
    tau.resize(r);
    for (int k = 0; k < r; ++k) tau[k] = data.tau[model.active_joints()[k]];
  }

  // The largest difference of a peer's torques from the recursion's, relative to the largest.
  double Difference(const double* peer) const {
    double largest = 0.0, difference = 0.0;
    for (int k = 0; k < tau.size(); ++k) {
      largest = std::max(largest, std::abs(tau[k]));
      difference = std::max(difference, std::abs(tau[k] - peer[k]));
    }
    return difference / largest;
  }
};

// A peer's law (SetState, Law) at the case: its torques' difference from the recursion's
// (<name>_torque_difference), its ns per call and its time over our step's, paired.
template <typename Peer>
void ReportPeer(benchmark::State& state, SteppedLaw& s, const PeerCase& c, const std::string& name,
                Peer& peer) {
  double tau[kMaxJoints], ours = 0.0, other = 0.0;
  peer.SetState(c.q.data(), c.qd.data());
  peer.Law(c.a.data(), tau);
  state.counters[name + "_torque_difference"] = c.Difference(tau);
  state.counters[name + "_over_ours"] = PairedRatio(
      kBatch, [&] { s.Step(); }, [&] { peer.Law(c.a.data(), tau); }, &ours, &other);
  benchmark::DoNotOptimize(tau[0]);
  state.counters[name + "_ns"] = other;
}

#endif

// Our step `s` against the MuJoCo and the KDL user's law at the same uniform chain (`model`,
// UniformChain's) and controlled set, each peer left out where its library is.
void ReportPeers(benchmark::State& state, SteppedLaw& s, const Model& model,
                 const OperationalCoordinates& set, const std::vector<std::string>& names) {
#if defined(PASSIVEARM_WITH_MUJOCO) || defined(PASSIVEARM_WITH_KDL)
  const PeerCase c(model, set, names);
#else
  (void)state, (void)s, (void)model, (void)set, (void)names;
#endif
#ifdef PASSIVEARM_WITH_MUJOCO
  bench::MujocoChain mujoco(c.active, c.controlled);
  ReportPeer(state, s, c, "mujoco", mujoco);
#endif
#ifdef PASSIVEARM_WITH_KDL
  testing::KdlLaw kdl(UniformChain(c.active), c.controlled);
  ReportPeer(state, s, c, "kdl", kdl);
#endif
}

#ifdef PASSIVEARM_WITH_MUJOCO
void BM_MujocoLawPaperArm(benchmark::State& state) {
  bench::MujocoArm arm;
  arm.Reset();
  arm.data()->qvel[0] = 0.3;
  arm.data()->qvel[1] = -0.2;
  double sink = 0.0;
  for (auto _ : state) {
    sink += arm.Law(0.1);
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_MujocoLawPaperArm);
#endif

// The paper's arm controlling y. The rows report against peers timed in the same process, in
// batches back to back with ours (PairedRatio): the dense row against the MuJoCo user's law
// (mujoco_over_ours), the recursive rows also against the dense law (dense_over_ours).
void RunPaperArm(benchmark::State& state, OperationalAlgorithm algorithm, bool measure) {
  const Model model = Model::FromDescription(PaperArm());
  SteppedLaw s = ReadyLaw(model, {"y"}, nullptr, algorithm, measure);
  Loop(state, s);
  if (!s.refusal.empty()) return;
  double ours = 0.0, other = 0.0;
  if (algorithm == OperationalAlgorithm::kRecursive) {
    SteppedLaw dense = ReadyLaw(model, {"y"});
    state.counters["dense_over_ours"] = PairedRatio(
        kBatch, [&] { s.Step(); }, [&] { dense.Step(); }, &ours, &other);
    state.counters["dense_ns"] = other;
    if (!dense.refusal.empty()) state.SkipWithError(dense.refusal.c_str());
  }
#ifdef PASSIVEARM_WITH_MUJOCO
  bench::MujocoArm arm;
  arm.Reset();
  arm.data()->qvel[0] = 0.3;
  arm.data()->qvel[1] = -0.2;
  double sink = 0.0;
  state.counters["mujoco_over_ours"] = PairedRatio(
      kBatch, [&] { s.Step(); }, [&] { sink += arm.Law(0.1); }, &ours, &other);
  benchmark::DoNotOptimize(sink);
  state.counters["mujoco_ns"] = other;
#endif
#ifdef PASSIVEARM_WITH_KDL
  testing::KdlLaw kdl(PaperArm(), {-2});
  double q[2], qd[2] = {0.3, -0.2}, a = 0.1, tau = 0.0;  // the MuJoCo row's state
  bench::ClosedFormArm::StartAngles(q);
  kdl.SetState(q, qd);
  kdl.Law(&a, &tau);
  {  // its torque against the recursion's at the same state
    const OperationalCoordinates set = OperationalCoordinates::Cartesian(model);
    RecursiveOperationalData data(model, set, CoordinateIndices(set, {"y"}, 1, "controlled"));
    Vector qv(2), qdv(2), av(1);
    qv << q[0], q[1];
    qdv << qd[0], qd[1];
    av << a;
    if (SolveOperationalTorques(model, qv, qdv, av, 0, &data) == RecursiveStatus::kOk)
      state.counters["kdl_torque_difference"] = std::abs(tau - data.tau[0]) / std::abs(data.tau[0]);
  }
  state.counters["kdl_over_ours"] = PairedRatio(
      kBatch, [&] { s.Step(); }, [&] { kdl.Law(&a, &tau); }, &ours, &other);
  benchmark::DoNotOptimize(tau);
  state.counters["kdl_ns"] = other;
#endif
  if (!s.refusal.empty()) state.SkipWithError(s.refusal.c_str());
}

void BM_ControlStepPaperArm(benchmark::State& state) {
  RunPaperArm(state, OperationalAlgorithm::kDense, true);
}
// A uniform chain with `active` joints controlling `ctrl` among the Cartesian set (dense law),
// against both peers (ReportPeers).
void RunChain(benchmark::State& state, const std::vector<bool>& active,
              const std::vector<std::string>& ctrl) {
  const Model model = Model::FromDescription(UniformChain(active));
  const OperationalCoordinates set = OperationalCoordinates::Cartesian(model);
  SteppedLaw s = ReadyLaw(model, ctrl, &set);
  Loop(state, s);
  if (!s.refusal.empty()) return;
  ReportPeers(state, s, model, set, ctrl);
  if (!s.refusal.empty()) state.SkipWithError(s.refusal.c_str());
}
void BM_ControlStepChain3(benchmark::State& state) {  // 2 active, 1 passive
  RunChain(state, {true, true, false}, {"x", "y"});
}
void BM_ControlStepChain4(benchmark::State& state) {  // 2 active, 2 passive
  RunChain(state, {true, false, true, false}, {"x", "y"});
}
void BM_ControlStepChain7(benchmark::State& state) {  // 4 active, 3 passive
  RunChain(state, {true, false, true, false, true, false, true}, {"x", "y", "theta", "q1"});
}

// The alternating chain of state.range(0) joints (joint 1 active, r = ceil(n / 2), controlled
// x, y and then the active joints' angles from the second one on; not theta: with the last
// joint passive, x, y and theta together are structurally singular), with the dense law or the
// recursion (with its coupling measure, or without). Every row reports against the MuJoCo and
// the KDL user's law at the same chain in the same process (ReportPeers, PairedRatio): each
// one's ns per call, its time over ours, and its torques' difference from the recursion's.
enum class Alternating { kDenseStep, kRecursive, kRecursiveWithoutMeasure };
void RunAlternating(benchmark::State& state, Alternating what) {
  const int n = static_cast<int>(state.range(0));
  const Model model = AlternatingChain(n);
  const OperationalCoordinates coordinates = AlternatingCoordinates(model);
  SteppedLaw s = ReadyLaw(model, AlternatingControlled(n), &coordinates,
                          what == Alternating::kDenseStep ? OperationalAlgorithm::kDense
                                                          : OperationalAlgorithm::kRecursive,
                          what != Alternating::kRecursiveWithoutMeasure);
  Loop(state, s);
  if (!s.refusal.empty()) return;
  ReportPeers(state, s, model, coordinates, AlternatingControlled(n));
  if (!s.refusal.empty()) state.SkipWithError(s.refusal.c_str());
}

void BM_ControlStepAlternating(benchmark::State& state) {
  RunAlternating(state, Alternating::kDenseStep);
}
void BM_ControlStepRecursivePaperArm(benchmark::State& state) {
  RunPaperArm(state, OperationalAlgorithm::kRecursive, true);
}
void BM_ControlStepRecursiveWithoutMeasurePaperArm(benchmark::State& state) {
  RunPaperArm(state, OperationalAlgorithm::kRecursive, false);
}
void BM_ControlStepRecursiveAlternating(benchmark::State& state) {
  RunAlternating(state, Alternating::kRecursive);
}
void BM_ControlStepRecursiveWithoutMeasureAlternating(benchmark::State& state) {
  RunAlternating(state, Alternating::kRecursiveWithoutMeasure);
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
