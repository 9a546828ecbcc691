#include "passivearm/identification/output_error.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "passivearm/model/articulated_dynamics.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/two_link_dynamics.hpp"
#include "passivearm/sim/runge_kutta.hpp"
#include "residual_correlation.hpp"

namespace passivearm::identification {
namespace {

// The arm under a held torque u with the joints in `locked` braked, as the ODE of y = (q, q̇):
// the articulated-body forward dynamics on the torque net of friction (two joints: its closed
// form, by value), the plant's own right-hand side; the dense M and LU took four fifths of a fit.
// A trial θ whose free joints' inertia is not positive definite (not a physical arm) gets
// non-finite derivatives, which the caller's check turns into a failed evaluation.
class HeldTorqueRhs final : public OdeRhs {
 public:
  HeldTorqueRhs(const Model& model, JointMask locked) : model_(model), locked_(locked) {
    u.setZero(model.dof());
    net_.setZero(model.dof());
  }
  int Evaluate(double, const double* y, double* ydot) noexcept override {
    const int n = model_.dof();
    constexpr double kInvalid = std::numeric_limits<double>::quiet_NaN();
    if (n == 2) {
      bool valid;
      const TwoLinkAccelerations a = TwoLinkFreeAccelerations(
          model_, y[0], y[1], y[2], y[3], u[0] - JointFriction(model_, 0, y[2]),
          u[1] - JointFriction(model_, 1, y[3]), locked_, 0, holding_, &valid);
      ydot[0] = y[2];
      ydot[1] = y[3];
      ydot[2] = valid ? a.qdd1 : kInvalid;
      ydot[3] = valid ? a.qdd2 : kInvalid;
      return 0;
    }
    for (int i = 0; i < n; ++i) net_[i] = u[i] - JointFriction(model_, i, y[n + i]);
    const Eigen::Map<const Eigen::VectorXd> q(y, n), qd(y + n, n);
    const bool valid = ArticulatedForwardDynamics(model_, q, qd, net_, locked_, 0, &data_);
    for (int i = 0; i < n; ++i) {
      ydot[i] = y[n + i];
      ydot[n + i] = valid ? data_.qdd[i] : kInvalid;
    }
    return 0;  // non-finite states are caught per sample by the caller
  }
  Vector u;  // the torque held over the current interval

 private:
  const Model& model_;
  JointMask locked_;
  Vector net_;
  double holding_[2] = {};
  ArticulatedData data_;
};

struct Window {
  const IdentificationLog* log;
  int begin, end;  // samples [begin, end]
  JointMask locked;
};

// Residuals of one window: simulated minus measured angles at every sample after the first.
class WindowResiduals final : public ceres::CostFunction {
 public:
  WindowResiduals(const Model& model, const Parametrization& set, const Window& w, double substep)
      : model_(model), set_(set), w_(w), substep_(substep) {
    n_ = model.dof();
    set_num_residuals((w.end - w.begin) * n_);
    mutable_parameter_block_sizes()->push_back(set.size());
    mutable_parameter_block_sizes()->push_back(2 * n_);
  }

  bool Simulate(const double* pi, const double* x0, double* residuals) const {
    Eigen::Map<const Eigen::VectorXd> p(pi, set_.size());
    const Eigen::VectorXd theta = set_.ToStandard(p);
    for (int k = 0; k < theta.size(); ++k) {
      if (!std::isfinite(theta[k])) return false;
    }
    const Model m = model_.WithTheta(theta);
    HeldTorqueRhs rhs(m, w_.locked);
    RungeKutta4 rk4(2 * n_, &rhs);
    Eigen::VectorXd y(2 * n_);
    for (int i = 0; i < n_; ++i) {
      y[i] = x0[i];
      y[n_ + i] = ((w_.locked >> i) & 1u) ? 0.0 : x0[n_ + i];
    }
    long steps = 0, evaluations = 0;
    for (int s = w_.begin; s < w_.end; ++s) {
      for (int i = 0; i < n_; ++i) rhs.u[i] = model_.is_active(i) ? w_.log->tau(s, i) : 0.0;
      rk4.Integrate(w_.log->time[s], w_.log->time[s + 1], substep_, y.data(), steps, evaluations);
      const auto q = y.head(n_), qd = y.tail(n_);
      if (!q.allFinite() || !qd.allFinite()) return false;
      for (int i = 0; i < n_; ++i) residuals[(s - w_.begin) * n_ + i] = q[i] - w_.log->q(s + 1, i);
    }
    return true;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!Simulate(parameters[0], parameters[1], residuals)) return false;
    if (!jacobians) return true;
    // Forward differences, block by block (the residuals at x are already there).
    const int R = num_residuals();
    std::vector<double> plus(R);
    for (int b = 0; b < 2; ++b) {
      if (!jacobians[b]) continue;
      const int size = b == 0 ? set_.size() : 2 * n_;
      std::vector<double> x(parameters[b], parameters[b] + size);
      for (int j = 0; j < size; ++j) {
        const double step = 1e-7 * std::max(1.0, std::abs(x[j]));
        const double keep = x[j];
        x[j] = keep + step;
        const bool ok = b == 0 ? Simulate(x.data(), parameters[1], plus.data())
                               : Simulate(parameters[0], x.data(), plus.data());
        x[j] = keep;
        if (!ok) return false;
        for (int r = 0; r < R; ++r) jacobians[b][r * size + j] = (plus[r] - residuals[r]) / step;
      }
    }
    return true;
  }

 private:
  const Model& model_;
  const Parametrization& set_;
  Window w_;
  double substep_;
  int n_;
};

// A Gaussian prior on π_k, as the residual scale (π_k − mean) / std. `scale` weighs it against
// the angle residuals (see FitOutputError).
class PriorResidual final : public ceres::CostFunction {
 public:
  PriorResidual(int index, int size, double mean, double std)
      : index_(index), mean_(mean), std_(std) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(size);
  }
  void set_scale(double scale) { scale_ = scale; }
  bool Evaluate(double const* const* x, double* r, double** jacobians) const override {
    r[0] = scale_ * (x[0][index_] - mean_) / std_;
    if (jacobians && jacobians[0]) {
      for (int j = 0; j < parameter_block_sizes()[0]; ++j)
        jacobians[0][j] = j == index_ ? scale_ / std_ : 0.0;
    }
    return true;
  }

 private:
  int index_;
  double mean_, std_, scale_ = 1.0;
};

// What the windows' residuals say at the current estimate: their variance s² (per degree of
// freedom) and the variance factor f of their correlation in time.
struct ResidualStatistics {
  double sum_of_squares = 0.0, variance = 0.0, inflation = 1.0;
  int count = 0;
};

ResidualStatistics WindowResidualStatistics(ceres::Problem& problem,
                                            const std::vector<ceres::ResidualBlockId>& blocks,
                                            const std::vector<Window>& windows, int n,
                                            int effective_parameters, int max_lag) {
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = blocks;
  std::vector<double> r;
  problem.Evaluate(eo, nullptr, &r, nullptr, nullptr);
  // The model's error drifts smoothly over a window (on real logs most of the residual): a
  // series per window and joint, pooled per joint.
  std::vector<int> series, joint;
  series.reserve(r.size());
  joint.reserve(r.size());
  for (size_t k = 0; k < windows.size(); ++k) {
    for (int s = windows[k].begin; s < windows[k].end; ++s) {
      for (int i = 0; i < n; ++i) {
        series.push_back(static_cast<int>(k) * n + i);
        joint.push_back(i);
      }
    }
  }
  PASSIVEARM_CHECK(series.size() == r.size());
  const Eigen::Map<const Eigen::VectorXd> residuals(r.data(), r.size());
  ResidualStatistics st;
  st.count = static_cast<int>(r.size());
  st.sum_of_squares = residuals.squaredNorm();
  st.variance = st.sum_of_squares / std::max(1, st.count - effective_parameters);
  st.inflation = CorrelationInflation(residuals, series, joint, max_lag);
  return st;
}

}  // namespace

void OutputErrorOptions::Validate() const {
  Require(std::isfinite(window) && window > 0.0, "window", "a time > 0 s", window);
  Require(std::isfinite(substep) && substep > 0.0, "substep", "a step > 0 s", substep);
  Require(max_iterations >= 1, "max_iterations", "at least 1", max_iterations);
  Require(
      linear_solver == OutputErrorSolver::kSchur || linear_solver == OutputErrorSolver::kDenseQr,
      "linear_solver", "schur or dense QR", static_cast<int>(linear_solver));
}

FitResult FitOutputError(const Model& model, const Parametrization& base_set,
                         const Eigen::VectorXd& start, const std::vector<IdentificationLog>& logs,
                         const EquationErrorOptions& ee, const OutputErrorOptions& options) {
  options.Validate();
  ee.Validate();
  const Parametrization set = SelectParameters(base_set, start, ee.free);
  const int n = model.dof(), p = set.size();
  // Windows inside brake segments.
  std::vector<Window> windows;
  for (const IdentificationLog& log : logs) {
    log.Validate(n);
    const int N = static_cast<int>(log.time.size());
    int s = 0;
    while (s < N - 1) {
      int e = s;
      while (e + 1 < N && log.brake.row(e + 1) == log.brake.row(s) &&
             log.SegmentOf(e + 1) == log.SegmentOf(s))
        ++e;
      JointMask locked = 0;
      for (int i = 0; i < n; ++i) {
        if (log.brake(s, i) && !model.is_active(i)) locked |= JointMask{1} << i;
      }
      for (int b = s; b < e;) {
        int end = b;
        while (end < e && log.time[end] - log.time[b] < options.window) ++end;
        if (end - b >= 3) windows.push_back({&log, b, end, locked});
        b = end;
      }
      s = e + 1;
    }
  }
  Require(!windows.empty(), "log", "brake segments long enough for a shooting window", "none");
  Eigen::VectorXd pi(p);
  for (int k = 0; k < p; ++k) pi[k] = start[base_set.IndexOf(set.names[k])];
  // Initial states from the measurements (central differences).
  std::vector<std::vector<double>> states;
  for (const Window& w : windows) {
    std::vector<double> x(2 * n);
    const int b = w.begin;
    for (int i = 0; i < n; ++i) {
      x[i] = w.log->q(b, i);
      const int a = std::max(0, b - 1), c = b + 1;
      x[n + i] = ((w.locked >> i) & 1u)
                     ? 0.0
                     : (w.log->q(c, i) - w.log->q(a, i)) / (w.log->time[c] - w.log->time[a]);
    }
    states.push_back(x);
  }
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> window_blocks;
  for (size_t k = 0; k < windows.size(); ++k) {
    window_blocks.push_back(
        problem.AddResidualBlock(new WindowResiduals(model, set, windows[k], options.substep),
                                 nullptr, pi.data(), states[k].data()));
    // A braked joint's velocity is zero, not a parameter: held constant, it leaves no empty
    // column in the Jacobian (which would make the covariance's sparse QR fail).
    std::vector<int> locked;
    for (int i = 0; i < n; ++i) {
      if ((windows[k].locked >> i) & 1u) locked.push_back(n + i);
    }
    if (!locked.empty())
      problem.SetManifold(states[k].data(), new ceres::SubsetManifold(2 * n, locked));
  }
  for (int k = 0; k < p; ++k) {
    if (!SignFreeParameter(set.names[k])) problem.SetParameterLowerBound(pi.data(), k, 0.0);
  }
  std::vector<PriorResidual*> priors;  // owned by `problem`
  for (const auto& [name, prior] : ee.priors) {
    const int k = set.IndexOf(name);
    Require(k >= 0, "prior." + name, "a prior on a fitted parameter", name);
    priors.push_back(new PriorResidual(k, p, prior.first, prior.second));
    problem.AddResidualBlock(priors.back(), nullptr, pi.data());
  }
  ceres::Solver::Options so;
  // Every window's residuals see π and that window's own state only (the structure of bundle
  // adjustment): the Schur complement eliminates the states, leaving a p x p system, where a
  // dense QR of the whole Jacobian (rows x (p + 2n windows)) took nearly all the time.
  if (options.linear_solver == OutputErrorSolver::kSchur) {
    so.linear_solver_type = ceres::DENSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (auto& x : states) ordering->AddElementToGroup(x.data(), 0);
    ordering->AddElementToGroup(pi.data(), 1);
    so.linear_solver_ordering = ordering;
  } else {
    so.linear_solver_type = ceres::DENSE_QR;
  }
  so.max_num_iterations = options.max_iterations;
  // Converged when an iteration lowers the cost by less than a move of the estimate by 1/100
  // of its standard deviation would raise it: ½ s² (1/100)², s² = 2C / (m − k) the residual
  // variance (m residuals, k parameters), i.e. a relative change of 1e-4 / (m − k). On real
  // logs the cost, mostly the model's error, creeps down for many iterations: Ceres' default
  // 1e-6 stopped five recordings about 0.15 standard deviations short, and the fixed 1e-15 this
  // replaces never stopped them at all. A noise-free log's cost falls by orders of magnitude per
  // iteration down to rounding, where neither test stops early.
  so.function_tolerance = 1e-4 / std::max(1, problem.NumResiduals() - problem.NumParameters());
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  // With priors: the angle residuals' noise is s² with the variance factor f of their
  // correlation, so the cost consistent with ½ ((π_k − mean) / std)² for a prior is
  // ½ Σ r² + ½ f s² ((π_k − mean) / std)²: the prior's scale is √(f s²). Both come from the
  // fit's own residuals, so the solve repeats from its result until that scale settles (within
  // 10%, at most five solves), starting from the residuals' level at the start.
  ResidualStatistics st;
  double prior_scale = 1.0;
  if (!priors.empty()) {
    st = WindowResidualStatistics(problem, window_blocks, windows, n, 0, 0);
    prior_scale = std::sqrt(st.sum_of_squares / std::max(1, st.count));
  }
  ceres::Solver::Summary summary;
  for (int solve = 0;; ++solve) {
    for (PriorResidual* prior : priors) prior->set_scale(prior_scale);
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) break;
    st = WindowResidualStatistics(problem, window_blocks, windows, n,
                                  summary.num_effective_parameters, ee.max_lag);
    const double settled = std::sqrt(st.inflation * st.variance);
    if (priors.empty() || solve == 4 || std::abs(settled / prior_scale - 1.0) < 0.1) break;
    prior_scale = settled;
  }
  FitResult res;
  res.method = "output error";
  res.solver_message = summary.BriefReport();
  res.names = set.names;
  res.estimate = pi;
  res.full = start;
  for (int k = 0; k < p; ++k) res.full[base_set.IndexOf(set.names[k])] = pi[k];
  res.rows = summary.num_residuals;
  if (!summary.IsSolutionUsable()) {
    res.status = FitStatus::kSolverFailure;
    res.message = summary.message;
    return res;
  }
  res.inflation = st.inflation;
  for (PriorResidual* prior : priors) prior->set_scale(std::sqrt(st.inflation * st.variance));
  // Covariance of π (states marginalised), scaled by the residual variance.
  // A sparse QR of the whole Jacobian keeps the covariance near linear in the log (its block
  // structure: each window's states touch only that window); a rank-deficient Jacobian, which
  // sparse QR refuses, falls back to the dense SVD's pseudo-inverse.
  std::vector<std::pair<const double*, const double*>> blocks = {{pi.data(), pi.data()}};
  for (const ceres::CovarianceAlgorithmType algorithm : {ceres::SPARSE_QR, ceres::DENSE_SVD}) {
    ceres::Covariance::Options co;
    co.algorithm_type = algorithm;
    if (algorithm == ceres::DENSE_SVD) co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    res.covariance.setConstant(p, p, NAN);
    if (covariance.Compute(blocks, &problem) &&
        covariance.GetCovarianceBlock(pi.data(), pi.data(), res.covariance.data()))
      break;
  }
  // (Jᵀ J + f s² / std² on each prior's entry)⁻¹ f s² = (Jᵀ J / (f s²) + 1 / std²)⁻¹: the data's
  // information divided by the correlation's factor, the priors' as given.
  res.covariance *= st.inflation * st.variance;
  res.stddev = res.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  res.correlation = res.covariance;
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j)
      res.correlation(i, j) = res.covariance(i, j) / (res.stddev[i] * res.stddev[j]);
  }
  res.residual_rms["angle"] = std::sqrt(st.sum_of_squares / std::max(1, st.count));
  res.message = summary.BriefReport();
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    res.status = FitStatus::kNoConvergence;
    res.message = "output error stopped at its iteration limit (" +
                  std::to_string(options.max_iterations) +
                  ") before convergence: " + summary.BriefReport();
  }
  return res;
}

}  // namespace passivearm::identification
