#include "passivearm/identification/equation_error.hpp"

#include <ceres/ceres.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "passivearm/model/error.hpp"
#include "passivearm/model/regressor.hpp"
#include "residual_correlation.hpp"

namespace passivearm::identification {
namespace {

// r = diag(w) (A π - b): linear, so the Jacobian is diag(w) A.
class LinearResiduals final : public ceres::CostFunction {
 public:
  LinearResiduals(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) : A_(A), b_(b) {
    set_num_residuals(static_cast<int>(A.rows()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(A.cols()));
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Map<const Eigen::VectorXd> x(parameters[0], A_.cols());
    Eigen::Map<Eigen::VectorXd>(residuals, A_.rows()) = A_ * x - b_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], A_.rows(), A_.cols()) = A_;
    }
    return true;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
};

// The physical parametrisation of the standard set: entry `inertia` of x holds the slack
// s = I - (mx² + my²) / m, and Apply() turns it back into I. Each of mx, my, m is an entry of x
// (index >= 0) or fixed at its value.
struct PhysicalLink {
  int inertia = -1, mx = -1, my = -1, mass = -1;
  double fixed_mx = 0.0, fixed_my = 0.0, fixed_mass = 0.0;
  double Shift(const double* x) const {
    const double a = mx >= 0 ? x[mx] : fixed_mx, b = my >= 0 ? x[my] : fixed_my;
    const double m = mass >= 0 ? x[mass] : fixed_mass;
    return (a * a + b * b) / std::max(m, 1e-12);
  }
};

void ApplyPhysical(const std::vector<PhysicalLink>& links, double* x) {
  for (const PhysicalLink& l : links) x[l.inertia] += l.Shift(x);
}

// r = A T(x) - b with T the physical parametrisation (numeric derivatives: T is cheap, A T is
// one matrix-vector product).
struct PhysicalResiduals {
  const Eigen::MatrixXd* A;
  const Eigen::VectorXd* b;
  const std::vector<PhysicalLink>* links;
  bool operator()(double const* const* parameters, double* residuals) const {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters[0], A->cols());
    ApplyPhysical(*links, x.data());
    Eigen::Map<Eigen::VectorXd>(residuals, A->rows()) = *A * x - *b;
    return true;
  }
};

int RowRank(const Eigen::MatrixXd& rows) {
  if (rows.rows() == 0 || rows.cols() == 0) return 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rows);
  qr.setThreshold(1e-9);
  return static_cast<int>(qr.rank());
}

// The null space's rows of the entries with a prior: the unseen directions the priors pin.
// Which entry of a dependent group the reduction names "dependent" is a pivoting choice that
// rounding can flip, so a prior on any entry of the group must count.
Eigen::MatrixXd PriorRows(const BaseParameterReport& report,
                          const std::map<std::string, std::pair<double, double>>& priors) {
  const Eigen::MatrixXd& N = report.null_space;
  Eigen::MatrixXd rows(0, N.cols());
  for (int k = 0; k < N.rows(); ++k) {
    if (!priors.count(report.names[k])) continue;
    rows.conservativeResize(rows.rows() + 1, Eigen::NoChange);
    rows.row(rows.rows() - 1) = N.row(k);
  }
  return rows;
}

}  // namespace

bool PriorsResolve(const BaseParameterReport& report,
                   const std::map<std::string, std::pair<double, double>>& priors) {
  return RowRank(PriorRows(report, priors)) == report.null_space.cols();
}

// The fewest entries whose values, kept from the starting model, remove every direction the data
// cannot see: masses first (weighed more easily than anything else), then rotor inertias, link
// inertias, first moments, friction. An entry is taken when it raises the rank of the null space
// restricted to the entries taken, starting from the entries with a prior, which are never taken
// (the prior separates).
std::vector<std::string> EntriesToKeep(
    const BaseParameterReport& report,
    const std::map<std::string, std::pair<double, double>>& priors) {
  const Eigen::MatrixXd& N = report.null_space;
  const int d = static_cast<int>(N.cols());
  std::vector<std::string> taken;
  Eigen::MatrixXd picked = PriorRows(report, priors);
  int rank = RowRank(picked);
  if (rank == d) return taken;
  auto order = [](const std::string& name) {
    for (const auto& [prefix, priority] : std::vector<std::pair<std::string, int>>{
             {"mx", 3}, {"my", 3}, {"m", 0}, {"JM", 1}, {"I", 2}, {"D", 4}, {"C", 4}}) {
      if (name.rfind(prefix, 0) == 0) return priority;
    }
    return 5;
  };
  std::vector<int> rows(N.rows());
  for (int k = 0; k < N.rows(); ++k) rows[k] = k;
  std::stable_sort(rows.begin(), rows.end(),
                   [&](int a, int b) { return order(report.names[a]) < order(report.names[b]); });
  for (int k : rows) {
    if (priors.count(report.names[k])) continue;
    Eigen::MatrixXd trial(picked.rows() + 1, d);
    trial << picked, N.row(k);
    const int trial_rank = RowRank(trial);
    if (trial_rank > rank) {
      picked = trial;
      rank = trial_rank;
      taken.push_back(report.names[k]);
      if (rank == d) break;
    }
  }
  return taken;
}

bool SignFreeParameter(const std::string& name) {
  return name.rfind("mx", 0) == 0 || name.rfind("my", 0) == 0 || name.rfind("tau0_", 0) == 0;
}

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kOk:
      return "ok";
    case FitStatus::kNotIdentifiable:
      return "not identifiable";
    case FitStatus::kSolverFailure:
      return "solver failure";
    case FitStatus::kNoConvergence:
      return "no convergence";
  }
  return "?";
}

void EquationErrorOptions::Validate() const {
  Require(!free.empty(), "params", "at least one parameter to fit", "none");
  for (const auto& [name, prior] : priors) {
    Require(std::isfinite(prior.first) && prior.second > 0.0, "prior." + name,
            "MEAN+-STD with STD > 0", NumberText(prior.first) + "+-" + NumberText(prior.second));
  }
  Require(max_lag >= 0, "max_lag", "a lag >= 0", max_lag);
  Require(std::isfinite(max_delay) && max_delay > 0.0, "max_delay", "a time > 0 s", max_delay);
}

namespace {

// Priors as (parameter index, (mean, std)).
using Priors = std::vector<std::pair<int, std::pair<double, double>>>;

// log v_s bounds when the Coulomb smoothing velocity is estimated (rad/s).
constexpr double kMinSmoothing = 1e-4, kMaxSmoothing = 10.0;

// The stacked rows with one torque-offset column per joint in `offset_joints` appended (a
// constant passes the filter unchanged).
RegressionRows BuildSystem(const Model& model, const Parametrization& set,
                           const std::vector<IdentificationLog>& logs, const FilterOptions& filter,
                           const SignalCorrections& corrections, bool passive_rows,
                           const std::vector<int>& offset_joints) {
  RegressionRows rs = BuildRegressionRows(model, set, logs, filter, corrections, passive_rows);
  const int p = set.size(), extra = static_cast<int>(offset_joints.size());
  if (extra == 0) return rs;
  rs.A.conservativeResize(Eigen::NoChange, p + extra);
  rs.raw_A.conservativeResize(Eigen::NoChange, p + extra);
  for (int r = 0; r < rs.rows(); ++r) {
    for (int c = 0; c < extra; ++c) {
      rs.A(r, p + c) = rs.raw_A(r, p + c) = rs.kind[r] == offset_joints[c] ? 1.0 : 0.0;
    }
  }
  return rs;
}

std::vector<int> OffsetJoints(const Model& model, bool torque_offset) {
  std::vector<int> out;
  for (int i = 0; torque_offset && i < model.dof(); ++i) {
    if (model.is_active(i)) out.push_back(i);
  }
  return out;
}

// Priors as extra rows (x_i - mean) / std.
void AppendPriors(const Priors& priors, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  const Eigen::Index N = A.rows();
  A.conservativeResize(N + priors.size(), Eigen::NoChange);
  b.conservativeResize(N + priors.size());
  for (size_t k = 0; k < priors.size(); ++k) {
    A.row(N + k).setZero();
    A(N + k, priors[k].first) = 1.0 / priors[k].second.second;
    b[N + k] = priors[k].second.first / priors[k].second.second;
  }
}

// The residual of the linear fit solved inside, as a function of the corrections
// (variable projection).
class ProjectedResidual {
 public:
  ProjectedResidual(const Model& model, const Parametrization& set,
                    const std::vector<IdentificationLog>& logs, const EquationErrorOptions& o,
                    const std::vector<int>& offset_joints, const Priors& priors, int rows)
      : model_(model),
        set_(set),
        logs_(logs),
        o_(o),
        offset_joints_(offset_joints),
        priors_(priors),
        rows_(rows) {}

  SignalCorrections Apply(const double* phi) const {
    SignalCorrections c = o_.corrections;
    int k = 0;
    if (o_.estimate_delay) c.delay = phi[k++];
    if (!o_.estimate_encoder_offset.empty() && c.encoder_offset.size() == 0)
      c.encoder_offset = Eigen::VectorXd::Zero(model_.dof());
    for (int j : o_.estimate_encoder_offset) c.encoder_offset[j] = phi[k++];
    if (o_.estimate_coulomb_smoothing) c.coulomb_smoothing_velocity = std::exp(phi[k++]);
    return c;
  }

  bool operator()(double const* const* parameters, double* residuals) const {
    const SignalCorrections c = Apply(parameters[0]);
    if (!std::isfinite(c.delay) || !std::isfinite(c.coulomb_smoothing_velocity) ||
        c.coulomb_smoothing_velocity < 0.0)
      return false;
    RegressionRows rs =
        BuildSystem(model_, set_, logs_, o_.filter, c, o_.passive_rows, offset_joints_);
    if (rs.A.rows() != rows_) return false;
    AppendPriors(priors_, rs.A, rs.b);
    const Eigen::VectorXd x = rs.A.colPivHouseholderQr().solve(rs.b);
    Eigen::Map<Eigen::VectorXd>(residuals, rs.A.rows()) = rs.A * x - rs.b;
    return true;
  }

 private:
  const Model& model_;
  const Parametrization& set_;
  const std::vector<IdentificationLog>& logs_;
  const EquationErrorOptions& o_;
  const std::vector<int>& offset_joints_;
  const Priors& priors_;
  int rows_;
};

}  // namespace

namespace {

// The nonlinear corrections (delay, encoder offsets) by variable projection: each trial value
// rebuilds the rows and solves the linear fit inside. Fills res.corrections and res.estimated;
// false (with res's status and message) if Ceres fails.
bool EstimateCorrections(const Model& model, const Parametrization& set,
                         const std::vector<IdentificationLog>& logs,
                         const EquationErrorOptions& options, const std::vector<int>& offset_joints,
                         const Priors& priors, int p, int rows, FitResult& res) {
  const int nc = (options.estimate_delay ? 1 : 0) +
                 static_cast<int>(options.estimate_encoder_offset.size()) +
                 (options.estimate_coulomb_smoothing ? 1 : 0);
  const int residuals = rows + static_cast<int>(priors.size());
  auto* functor = new ProjectedResidual(model, set, logs, options, offset_joints, priors, rows);
  auto* cost = new ceres::DynamicNumericDiffCostFunction<ProjectedResidual, ceres::CENTRAL>(
      functor, ceres::TAKE_OWNERSHIP);
  cost->AddParameterBlock(nc);
  cost->SetNumResiduals(residuals);
  Eigen::VectorXd phi(nc);
  int k = 0;
  if (options.estimate_delay) phi[k++] = options.corrections.delay;
  for (int j : options.estimate_encoder_offset) {
    phi[k++] =
        options.corrections.encoder_offset.size() ? options.corrections.encoder_offset[j] : 0.0;
  }
  const int smoothing = options.estimate_coulomb_smoothing ? k : -1;  // index in phi
  if (options.estimate_coulomb_smoothing) {
    const double v = options.corrections.coulomb_smoothing_velocity > 0.0
                         ? options.corrections.coulomb_smoothing_velocity
                         : model.coulomb_smoothing_velocity();
    phi[k++] = std::log(std::clamp(v, kMinSmoothing, kMaxSmoothing));
  }
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, phi.data());
  if (options.estimate_delay) {
    problem.SetParameterLowerBound(phi.data(), 0, -options.max_delay);
    problem.SetParameterUpperBound(phi.data(), 0, options.max_delay);
  }
  if (smoothing >= 0) {
    problem.SetParameterLowerBound(phi.data(), smoothing, std::log(kMinSmoothing));
    problem.SetParameterUpperBound(phi.data(), smoothing, std::log(kMaxSmoothing));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 30;
  so.function_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    res.status = FitStatus::kSolverFailure;
    res.message = "estimating the corrections failed: " + summary.message;
    return false;
  }
  res.corrections = functor->Apply(phi.data());
  res.estimated.value = phi;
  if (options.estimate_delay) res.estimated.names.push_back("delay");
  for (int j : options.estimate_encoder_offset)
    res.estimated.names.push_back("offset_q" + std::to_string(j + 1));
  if (smoothing >= 0) res.estimated.names.push_back("coulomb_smoothing_velocity");
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{phi.data(), phi.data()}};
  Eigen::MatrixXd cov(nc, nc);
  if (covariance.Compute(blocks, &problem) &&
      covariance.GetCovarianceBlock(phi.data(), phi.data(), cov.data())) {
    const double sigma2 = 2.0 * summary.final_cost / std::max(1, residuals - nc - p);
    res.estimated.stddev = (cov.diagonal() * sigma2).cwiseMax(0.0).cwiseSqrt();
    // A rank-deficient Jacobian leaves zero rows in the pseudo-inverse.
    for (int c = 0; c < nc; ++c) res.estimated.identifiable &= cov(c, c) > 0.0;
  } else {
    res.estimated.stddev = Eigen::VectorXd::Constant(nc, NAN);
    res.estimated.identifiable = false;
  }
  if (smoothing >= 0) {  // from log v_s to v_s (first order for the std)
    res.estimated.value[smoothing] = std::exp(phi[smoothing]);
    res.estimated.stddev[smoothing] *= res.estimated.value[smoothing];
  }
  return true;
}

// The links the physical parametrisation constrains: those whose inertia is fitted.
std::vector<PhysicalLink> PhysicalLinks(const Model& model, const Parametrization& base_set,
                                        const Parametrization& set, const Eigen::VectorXd& values,
                                        const EquationErrorOptions& options) {
  std::vector<PhysicalLink> physical;
  if (!options.physical) return physical;
  Require(base_set.name == "standard", "physical", "the standard set", base_set.name);
  for (int i = 1; i <= model.dof(); ++i) {
    const std::string s = std::to_string(i);
    PhysicalLink l;
    l.inertia = set.IndexOf("I" + s);
    if (l.inertia < 0) continue;
    l.mx = set.IndexOf("mx" + s);
    l.my = set.IndexOf("my" + s);
    l.mass = set.IndexOf("m" + s);
    l.fixed_mx = values[base_set.IndexOf("mx" + s)];
    l.fixed_my = values[base_set.IndexOf("my" + s)];
    l.fixed_mass = values[base_set.IndexOf("m" + s)];
    physical.push_back(l);
  }
  return physical;
}

// The bounded linear fit of A θ = b with row weights w (two passes call it): the parameters
// that must not be negative are bounded at 0; with --physical, the links' inertia through a
// slack and two starts (the problem is then not convex).
class BoundedFit {
 public:
  BoundedFit(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Priors& priors,
             std::vector<PhysicalLink> physical, const std::vector<std::string>& names,
             Eigen::VectorXd start, FitResult& res)
      : A_(A),
        b_(b),
        priors_(priors),
        physical_(std::move(physical)),
        names_(names),
        start_(std::move(start)),
        res_(res) {}

  bool Solve(const Eigen::VectorXd& w, Eigen::VectorXd& x) {
    Eigen::MatrixXd Af = w.asDiagonal() * A_;
    Eigen::VectorXd bf = w.asDiagonal() * b_;
    AppendPriors(priors_, Af, bf);
    x = start_;
    double cost = 0.0;
    if (physical_.empty()) return SolveFrom(Af, bf, x, cost);
    // The physical problem is not convex: start also from the free (linear) optimum moved onto
    // the feasible set (first moments scaled down where they exceed I m), keep the better end.
    Eigen::VectorXd y = x;
    {
      std::vector<PhysicalLink> saved;
      saved.swap(physical_);
      double unused = 0.0;
      const bool ok = SolveFrom(Af, bf, y, unused);
      saved.swap(physical_);
      if (!ok) return false;
    }
    for (const PhysicalLink& l : physical_) {
      const double m = l.mass >= 0 ? y[l.mass] : l.fixed_mass;
      double* mx = l.mx >= 0 ? &y[l.mx] : nullptr;
      double* my = l.my >= 0 ? &y[l.my] : nullptr;
      const double first = l.Shift(y.data()) * std::max(m, 1e-12);
      if (first > y[l.inertia] * m && first > 0.0) {
        const double scale = std::sqrt(std::max(0.0, y[l.inertia] * m) / first);
        if (mx) *mx *= scale;
        if (my) *my *= scale;
      }
    }
    double cost_x = 0.0, cost_y = 0.0;
    if (!SolveFrom(Af, bf, x, cost_x)) return false;
    const std::string message_x = res_.solver_message;
    const ceres::TerminationType termination_x = termination_;
    if (!SolveFrom(Af, bf, y, cost_y)) return false;
    if (cost_x <= cost_y) {
      y = x;
      res_.solver_message = message_x;
      termination_ = termination_x;
    }
    x = y;
    return true;
  }
  ceres::TerminationType termination() const { return termination_; }

 private:
  // One bounded least-squares solve from x (in place); the final cost in `cost`.
  bool SolveFrom(const Eigen::MatrixXd& Af, const Eigen::VectorXd& bf, Eigen::VectorXd& x,
                 double& cost) {
    const int p = static_cast<int>(x.size());
    ceres::Problem problem;
    PhysicalResiduals physical_residuals{&Af, &bf, &physical_};
    if (physical_.empty()) {
      problem.AddResidualBlock(new LinearResiduals(Af, bf), nullptr, x.data());
    } else {
      for (const PhysicalLink& l : physical_)  // from I to its slack
        x[l.inertia] = std::max(0.0, x[l.inertia] - l.Shift(x.data()));
      auto* cost_function =
          new ceres::DynamicNumericDiffCostFunction<PhysicalResiduals, ceres::CENTRAL>(
              &physical_residuals, ceres::DO_NOT_TAKE_OWNERSHIP);
      cost_function->AddParameterBlock(p);
      cost_function->SetNumResiduals(static_cast<int>(Af.rows()));
      problem.AddResidualBlock(cost_function, nullptr, x.data());
    }
    for (int k = 0; k < p; ++k) {
      if (!SignFreeParameter(names_[k])) problem.SetParameterLowerBound(x.data(), k, 0.0);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 500;  // a convex problem: LM with bounds may need many steps
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      res_.message = summary.message;
      return false;
    }
    termination_ = summary.termination_type;
    res_.solver_message = summary.message;
    cost = summary.final_cost;
    ApplyPhysical(physical_, x.data());  // the slack back to I (nothing without --physical)
    return true;
  }

  const Eigen::MatrixXd& A_;
  const Eigen::VectorXd& b_;
  const Priors& priors_;
  std::vector<PhysicalLink> physical_;
  const std::vector<std::string>& names_;
  Eigen::VectorXd start_;
  FitResult& res_;
  ceres::TerminationType termination_ = ceres::CONVERGENCE;
};

// Sum of squared residuals and the row count per kind of row.
void SumsByKind(const Eigen::VectorXd& r, const std::vector<int>& kind, std::map<int, double>& ss,
                std::map<int, int>& count) {
  ss.clear();
  count.clear();
  for (int i = 0; i < static_cast<int>(r.size()); ++i) {
    ss[kind[i]] += r[i] * r[i];
    count[kind[i]] += 1;
  }
}

// 1 - R² of each column of Aw regressed on the others.
Eigen::VectorXd ColumnExcitation(const Eigen::MatrixXd& Aw) {
  const int N = static_cast<int>(Aw.rows()), p = static_cast<int>(Aw.cols());
  Eigen::VectorXd excitation(p);
  for (int k = 0; k < p; ++k) {
    const double norm2 = Aw.col(k).squaredNorm();
    if (!(norm2 > 0.0)) {
      excitation[k] = 0.0;
      continue;
    }
    if (p == 1) {
      excitation[k] = 1.0;
      continue;
    }
    Eigen::MatrixXd others(N, p - 1);
    for (int j = 0, c = 0; j < p; ++j) {
      if (j != k) others.col(c++) = Aw.col(j);
    }
    const Eigen::VectorXd coef = others.colPivHouseholderQr().solve(Aw.col(k));
    excitation[k] = std::clamp((Aw.col(k) - others * coef).squaredNorm() / norm2, 0.0, 1.0);
  }
  return excitation;
}

// The data's information, scaled by the residual variance and the correlation inflation, plus
// the priors' own information, never inflated (so posterior <= prior), inverted. Directions
// below the reciprocal condition 1e-14 (Ceres' default) are dropped.
Eigen::MatrixXd ParameterCovariance(const Eigen::MatrixXd& A, const Eigen::VectorXd& w,
                                    double variance, const Priors& priors) {
  const int N = static_cast<int>(A.rows()), p = static_cast<int>(A.cols());
  Eigen::MatrixXd J(N + static_cast<int>(priors.size()), p);
  J.topRows(N) = (w / std::sqrt(variance)).asDiagonal() * A;
  for (size_t k = 0; k < priors.size(); ++k) {
    J.row(N + k).setZero();
    J(N + k, priors[k].first) = 1.0 / priors[k].second.second;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(J);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(p);
  for (int k = 0; k < p; ++k) {
    if (sv[0] > 0 && sv[k] > 1e-14 * sv[0]) inv[k] = 1.0 / (sv[k] * sv[k]);
  }
  Eigen::MatrixXd covariance;
  covariance = svd.matrixV() * inv.asDiagonal() * svd.matrixV().transpose();
  return covariance;
}

// Standard deviations and correlations from res.covariance, and the values of the identifiable
// combinations (with their std from the same covariance).
void DescribeUncertainty(const std::vector<std::string>& names, const Eigen::VectorXd& x,
                         FitResult& res) {
  const int p = static_cast<int>(x.size());
  res.stddev = res.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  res.correlation = res.covariance;
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) {
      const double d = res.stddev[i] * res.stddev[j];
      res.correlation(i, j) = d > 0 ? res.covariance(i, j) / d : NAN;
    }
  }
  for (const BaseCombination& c : res.identifiability.base) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
    for (const auto& [name, coef] : c.terms)
      g[std::find(names.begin(), names.end(), name) - names.begin()] = coef;
    res.combination_value.push_back(g.dot(x));
    res.combination_std.push_back(std::sqrt(std::max(0.0, g.dot(res.covariance * g))));
  }
}

}  // namespace

namespace {

// options.cross_validate_weighting: leave one segment out, with and without the weights.
FitResult FitWithCrossValidatedWeighting(const Model& model, const Parametrization& base_set,
                                         const Eigen::VectorXd& values,
                                         const std::vector<IdentificationLog>& logs,
                                         const EquationErrorOptions& options) {
  std::vector<std::pair<size_t, int>> folds;
  for (size_t l = 0; l < logs.size(); ++l) {
    for (int s : SegmentsOf(logs[l])) folds.push_back({l, s});
  }
  Require(folds.size() >= 2, "cross_validate_weighting",
          "logs with at least 2 segments (recordings) in all", folds.size());
  EquationErrorOptions inner = options;
  inner.cross_validate_weighting = false;
  double score[2] = {0.0, 0.0};  // [0] unweighted, [1] weighted
  for (int w = 0; w < 2; ++w) {
    inner.weighted = w == 1;
    for (const auto& [l, s] : folds) {
      std::vector<IdentificationLog> train;
      IdentificationLog held;
      for (size_t m = 0; m < logs.size(); ++m) {
        if (m != l) {
          train.push_back(logs[m]);
          continue;
        }
        auto [rest, one] = SplitOffSegment(logs[m], s);
        held = std::move(one);
        if (rest.time.size() > 0) train.push_back(std::move(rest));
      }
      FitResult f = FitEquationError(model, base_set, values, train, inner);
      if (f.status != FitStatus::kOk) {
        f.message = "cross-validation, the fit without " + held.name + ": " + f.message;
        return f;
      }
      const TorquePrediction p = PredictTorque(model, base_set, f.full, f.torque_offset, {held},
                                               inner.filter, f.corrections);
      for (Eigen::Index j = 0; j < p.nrms.size(); ++j) {
        if (std::isfinite(p.nrms[j])) score[w] += p.nrms[j] * p.nrms[j];
      }
    }
  }
  EquationErrorOptions chosen = inner;
  chosen.weighted = score[1] < score[0];
  FitResult res = FitEquationError(model, base_set, values, logs, chosen);
  res.cv_folds = static_cast<int>(folds.size());
  res.cv_weighted = score[1] / folds.size();
  res.cv_unweighted = score[0] / folds.size();
  return res;
}

}  // namespace

FitResult FitEquationError(const Model& model, const Parametrization& base_set,
                           const Eigen::VectorXd& values,
                           const std::vector<IdentificationLog>& logs,
                           const EquationErrorOptions& options) {
  options.Validate();
  if (options.cross_validate_weighting) {
    return FitWithCrossValidatedWeighting(model, base_set, values, logs, options);
  }
  const int n = model.dof();
  for (int j : options.estimate_encoder_offset) {
    Require(j >= 0 && j < n, "estimate_encoder_offset", "joints 1.." + std::to_string(n), j + 1);
  }
  const Parametrization set = SelectParameters(base_set, values, options.free);
  const std::vector<int> offset_joints = OffsetJoints(model, options.torque_offset);
  std::vector<std::string> names = set.names;
  for (int j : offset_joints) names.push_back("tau0_" + std::to_string(j + 1));
  for (const auto& [name, prior] : options.priors) {
    Require(std::find(names.begin(), names.end(), name) != names.end(), "prior." + name,
            "a prior on a fitted parameter", name);
  }
  const int p = static_cast<int>(names.size()), ps = set.size();
  Priors priors;
  for (const auto& [name, prior] : options.priors)
    priors.push_back(
        {static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin()), prior});

  FitResult res;
  res.names = names;
  res.corrections = options.corrections;
  RegressionRows rs = BuildSystem(model, set, logs, options.filter, options.corrections,
                                  options.passive_rows, offset_joints);
  if (rs.A.rows() < p) {
    throw InvalidInput("log", "expected enough usable samples to fit " + std::to_string(p) +
                                  " parameters, got " + std::to_string(rs.A.rows()) +
                                  " rows (too short, or every segment shorter than the filter "
                                  "edge)");
  }
  // A log whose driven joints' torque is zero throughout: the estimate would be whatever the
  // bounds and fixed entries make of "no torque" (m2 = 0, J_M = 0); the fit runs for its
  // diagnostics and is then refused.
  bool any_torque = false;
  for (const IdentificationLog& log : logs) {
    for (int i = 0; i < n; ++i)
      any_torque = any_torque || (model.is_active(i) && log.tau.col(i).cwiseAbs().maxCoeff() > 0.0);
  }
  // Nonlinear corrections first (variable projection), then the linear fit with them.
  if (options.estimate_delay || !options.estimate_encoder_offset.empty() ||
      options.estimate_coulomb_smoothing) {
    if (!EstimateCorrections(model, set, logs, options, offset_joints, priors, p,
                             static_cast<int>(rs.A.rows()), res))
      return res;
    rs = BuildSystem(model, set, logs, options.filter, res.corrections, options.passive_rows,
                     offset_joints);
  }
  const Eigen::MatrixXd& A = rs.A;
  const Eigen::VectorXd& b = rs.b;
  const std::vector<int>& kind = rs.kind;
  const int N = static_cast<int>(A.rows());
  res.rows = N;
  res.samples = rs.samples;
  res.rejected = rs.rejected;

  // Identifiability on this data (priors add information: only entries without one matter).
  res.identifiability = ReduceRegressor(A, names, set.name);
  const bool unresolved = !PriorsResolve(res.identifiability, options.priors);

  Eigen::VectorXd start = Eigen::VectorXd::Zero(p);
  for (int k = 0; k < ps; ++k) start[k] = values[base_set.IndexOf(set.names[k])];
  BoundedFit fit(A, b, priors, PhysicalLinks(model, base_set, set, values, options), names, start,
                 res);
  // Pass 1: ordinary least squares; its residuals set the weights of pass 2.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(N), x(p);
  if (!fit.Solve(w, x)) {
    res.status = FitStatus::kSolverFailure;
    return res;
  }
  std::map<int, double> ss;
  std::map<int, int> count;
  SumsByKind(A * x - b, kind, ss, count);
  res.weighted = options.weighted;
  if (options.weighted) {
    for (int i = 0; i < N; ++i) {
      const double sd = std::sqrt(ss[kind[i]] / count[kind[i]]);
      w[i] = sd > 0.0 ? 1.0 / sd : 1.0;
    }
  }
  if (!fit.Solve(w, x)) {
    res.status = FitStatus::kSolverFailure;
    return res;
  }
  const Eigen::VectorXd r = A * x - b;
  const Eigen::VectorXd rw = w.asDiagonal() * r;
  res.residuals = rw;
  SumsByKind(r, kind, ss, count);
  for (const auto& [k, s] : ss) {
    const std::string kind_name =
        k < n ? "tau" + std::to_string(k + 1) : "passive" + std::to_string(k - n + 1);
    res.residual_rms[kind_name] = std::sqrt(s / count[k]);
  }
  // Variance: the weighted residual variance, inflated by the residuals' correlation.
  const double sigma2 = rw.squaredNorm() / std::max(1, N - p);
  res.inflation = CorrelationInflation(rw, kind, kind, options.max_lag);  // a series per kind
  res.excitation = ColumnExcitation(w.asDiagonal() * A);
  res.covariance = ParameterCovariance(A, w, sigma2 * res.inflation, priors);
  res.estimate = x;
  DescribeUncertainty(names, x, res);
  res.full = values;
  for (int k = 0; k < ps; ++k) res.full[base_set.IndexOf(set.names[k])] = x[k];
  res.torque_offset = Eigen::VectorXd::Zero(n);
  for (size_t c = 0; c < offset_joints.size(); ++c) res.torque_offset[offset_joints[c]] = x[ps + c];
  if (fit.termination() == ceres::NO_CONVERGENCE) {
    res.status = FitStatus::kNoConvergence;
    res.message = "the solver stopped before convergence: " + res.solver_message;
  }
  if (!any_torque) {
    res.status = FitStatus::kNotIdentifiable;
    res.message =
        "the logged torque of every driven joint is zero throughout: nothing in the logs sets the "
        "parameters' scale (an arm at rest, or a log without its torque column)";
    return res;
  }
  if (unresolved) {
    res.status = FitStatus::kNotIdentifiable;
    std::string which;
    const auto name = [&](const std::string& d) {
      if (!options.priors.count(d)) which += (which.empty() ? "" : ", ") + d;
    };
    for (const auto& d : res.identifiability.dependent) name(d);
    for (const auto& d : res.identifiability.no_effect) name(d);
    // Every named entry has a prior, but the priors leave a direction: name what would pin it.
    if (which.empty()) {
      for (const auto& d : EntriesToKeep(res.identifiability, options.priors)) name(d);
    }
    res.message =
        "not separately identifiable from this data: " + which +
        ". Only the combinations above are; give --fix NAME=VALUE or --prior NAME=MEAN+-STD "
        "for the others";
  }
  return res;
}

std::string FitResult::Report() const {
  std::ostringstream os;
  char buf[256];
  os << method << " fit: " << rows << " rows";
  if (samples > 0) os << " from " << samples << " samples";
  if (rejected > 0) os << " (" << rejected << " rows left out by the reversal guard)";
  os << ", status " << ToString(status) << "\n";
  if (cv_folds > 0) {
    std::snprintf(buf, sizeof(buf),
                  "row weighting by cross-validation over %d segments: %s (mean summed NRMS^2 of "
                  "the held-out segment: weighted %.4f, unweighted %.4f)\n",
                  cv_folds, weighted ? "weighted" : "unweighted", cv_weighted, cv_unweighted);
    os << buf;
  } else if (!weighted) {
    os << "rows unweighted\n";
  }
  os << "identifiability: rank " << identifiability.rank << " of " << identifiability.num_params
     << ", condition number " << identifiability.condition_number << "\n";
  os << "identifiable combinations:\n";
  for (size_t k = 0; k < identifiability.base.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "  %-28s = %.6g +- %.3g\n",
                  identifiability.base[k].ToString().c_str(), combination_value[k],
                  combination_std[k]);
    os << buf;
  }
  if (identifiability.null_space.cols() > 0) {
    os << "null space (directions the data cannot see):\n";
    for (Eigen::Index c = 0; c < identifiability.null_space.cols(); ++c) {
      os << "  ";
      bool first = true;
      for (Eigen::Index k = 0; k < identifiability.null_space.rows(); ++k) {
        const double v = identifiability.null_space(k, c);
        if (std::abs(v) < 1e-12) continue;
        std::snprintf(buf, sizeof(buf), "%s%.6g %s", first ? "" : " + ", v,
                      identifiability.names[k].c_str());
        os << buf;
        first = false;
      }
      os << "\n";
    }
  }
  if (excitation.size() == static_cast<Eigen::Index>(names.size())) {
    os << "excitation (share of each column the others do not explain):";
    for (size_t k = 0; k < names.size(); ++k) {
      std::snprintf(buf, sizeof(buf), " %s %.3g", names[k].c_str(), excitation[k]);
      os << buf;
    }
    os << "\n";
  }
  if (status == FitStatus::kOk) {
    os << "estimates (std, relative std):\n";
    for (size_t k = 0; k < names.size(); ++k) {
      // Two significant digits below 1% (a well-excited parameter's 0.0024% is not "0.00%").
      const double relative = estimate[k] != 0 ? 100.0 * stddev[k] / std::abs(estimate[k]) : NAN;
      std::snprintf(
          buf, sizeof(buf),
          relative < 1.0 ? "  %-6s = %.6g +- %.3g (%.2g%%)\n" : "  %-6s = %.6g +- %.3g (%.1f%%)\n",
          names[k].c_str(), estimate[k], stddev[k], relative);
      os << buf;
    }
    if (names.size() > 1) {
      os << "correlations:\n";
      for (size_t i = 0; i < names.size(); ++i) {
        os << "  " << names[i];
        for (size_t j = 0; j < names.size(); ++j) {
          std::snprintf(buf, sizeof(buf), " %+.2f", correlation(i, j));
          os << buf;
        }
        os << "\n";
      }
    }
  } else {
    os << message << "\n";
  }
  if (!estimated.names.empty()) {
    os << "corrections (variable projection)"
       << (estimated.identifiable ? "" : " -- NOT identifiable from this data and parametrisation")
       << ":\n";
    for (size_t k = 0; k < estimated.names.size(); ++k) {
      const std::string& name = estimated.names[k];
      const char* unit =
          name == "delay" ? "s" : (name == "coulomb_smoothing_velocity" ? "rad/s" : "rad");
      std::snprintf(buf, sizeof(buf), "  %-10s = %.6g +- %.3g %s\n", name.c_str(),
                    estimated.value[k], estimated.stddev[k], unit);
      os << buf;
    }
  }
  os << "residual rms (torque rows N m, angles rad):";
  for (const auto& [k, v] : residual_rms) {
    std::snprintf(buf, sizeof(buf), " %s %.3g", k.c_str(), v);
    os << buf;
  }
  std::snprintf(buf, sizeof(buf), "\nstd inflated by %.2f for residual correlation\n",
                std::sqrt(inflation));
  os << buf;
  return os.str();
}

TorquePrediction PredictTorque(const Model& model, const Parametrization& set,
                               const Eigen::VectorXd& full, const Eigen::VectorXd& torque_offset,
                               const std::vector<IdentificationLog>& logs,
                               const FilterOptions& filter, const SignalCorrections& corrections) {
  Require(full.size() == set.size(), "model",
          "a value for each of the set's " + std::to_string(set.size()) + " entries", full.size());
  const int n = model.dof();
  // Rows of the standard set: A θ is the predicted torque, b the logged one.
  const Eigen::VectorXd theta = set.ToStandard(full);
  const RegressionRows rows = BuildRegressionRows(model, StandardSet(n), logs, filter, corrections,
                                                  /*passive_rows=*/false);
  TorquePrediction out;
  std::vector<int> column(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!model.is_active(i)) continue;
    column[i] = static_cast<int>(out.joints.size());
    out.joints.push_back("tau" + std::to_string(i + 1));
  }
  const int m = static_cast<int>(out.joints.size());
  Eigen::VectorXd se = Eigen::VectorXd::Zero(m), st = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd raw_se = se, raw_st = st;
  out.count = Eigen::VectorXi::Zero(m);
  const Eigen::VectorXd predicted = rows.A * theta, raw_predicted = rows.raw_A * theta;
  out.time.resize(rows.rows());
  out.measured.resize(rows.rows());
  out.predicted.resize(rows.rows());
  out.joint.resize(rows.rows());
  out.piece.resize(rows.rows());
  for (int r = 0; r < rows.rows(); ++r) {
    const int i = rows.kind[r], c = column[i];
    const double offset = torque_offset.size() ? torque_offset[i] : 0.0;
    const double e = predicted[r] + offset - rows.b[r];
    out.time[r] = rows.time[r];
    out.measured[r] = rows.b[r];
    out.predicted[r] = predicted[r] + offset;
    out.joint[r] = i;
    out.piece[r] = rows.piece[r];
    const double raw_e = raw_predicted[r] + offset - rows.raw_b[r];
    ++out.count[c];
    se[c] += e * e;
    st[c] += rows.b[r] * rows.b[r];
    raw_se[c] += raw_e * raw_e;
    raw_st[c] += rows.raw_b[r] * rows.raw_b[r];
  }
  out.samples = out.count.size() ? out.count.maxCoeff() : 0;
  auto finish = [&](const Eigen::VectorXd& e2, const Eigen::VectorXd& t2, Eigen::VectorXd& rms,
                    Eigen::VectorXd& nrms) {
    rms.resize(m);
    nrms.resize(m);
    for (int c = 0; c < m; ++c) {
      rms[c] = out.count[c] ? std::sqrt(e2[c] / out.count[c]) : NAN;
      nrms[c] = t2[c] > 0 ? std::sqrt(e2[c] / t2[c]) : NAN;
    }
  };
  finish(se, st, out.rms, out.nrms);
  finish(raw_se, raw_st, out.raw_rms, out.raw_nrms);
  return out;
}

}  // namespace passivearm::identification
