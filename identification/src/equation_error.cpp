#include "passivearm/identification/equation_error.hpp"

#include <ceres/ceres.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "passivearm/error.hpp"
#include "passivearm/regressor.hpp"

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

}  // namespace

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kOk:
      return "ok";
    case FitStatus::kNotIdentifiable:
      return "not identifiable";
    case FitStatus::kSolverFailure:
      return "solver failure";
  }
  return "?";
}

void EquationErrorOptions::Validate() const {
  Require(!free.empty(), "params", "at least one parameter to fit", "none");
  for (const auto& [name, prior] : priors) {
    Require(std::isfinite(prior.first) && prior.second > 0.0, "prior." + name,
            "MEAN+-STD with STD > 0",
            std::to_string(prior.first) + "+-" + std::to_string(prior.second));
  }
  Require(max_lag >= 0, "max_lag", "a lag >= 0", max_lag);
}

FitResult FitEquationError(const Model& model, const Parametrization& base_set,
                           const Eigen::VectorXd& values,
                           const std::vector<IdentificationLog>& logs,
                           const EquationErrorOptions& options) {
  options.Validate();
  const Parametrization set = SelectParameters(base_set, values, options.free);
  for (const auto& [name, prior] : options.priors) {
    Require(set.IndexOf(name) >= 0, "prior." + name, "a prior on a fitted parameter", name);
  }
  const int p = set.size(), n = model.dof();
  const std::vector<RegressionSample> samples = BuildRegressionSamples(model, logs, options.filter);
  if (samples.size() < static_cast<size_t>(p)) {
    throw InvalidInput("log", "expected enough usable samples to fit " + std::to_string(p) +
                                  " parameters, got " + std::to_string(samples.size()) +
                                  " (too short, or every segment shorter than the filter edge)");
  }
  // Rows: kind k = joint index for active torque rows, n + joint for passive zero-torque rows.
  std::vector<int> kind;
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> target;
  RegressorMatrix Y;
  for (const RegressionSample& s : samples) {
    Regressor(model, s.q, s.qd, s.qdd, Y);
    const Eigen::MatrixXd Yt = Eigen::MatrixXd(Y) * set.to_standard;
    const Eigen::VectorXd known = Eigen::MatrixXd(Y) * set.offset;
    for (int i = 0; i < n; ++i) {
      const bool active = model.is_active(i);
      if (!active && (((s.locked >> i) & 1u) || !options.passive_rows)) continue;
      rows.push_back(Yt.row(i).transpose());
      target.push_back((active ? s.tau[i] : 0.0) - known[i]);
      kind.push_back(active ? i : n + i);
    }
  }
  const int N = static_cast<int>(rows.size());
  Eigen::MatrixXd A(N, p);
  Eigen::VectorXd b(N);
  for (int r = 0; r < N; ++r) {
    A.row(r) = rows[r].transpose();
    b[r] = target[r];
  }
  FitResult res;
  res.names = set.names;
  res.rows = N;
  auto kind_name = [&](int k) {
    return k < n ? "tau" + std::to_string(k + 1) : "passive" + std::to_string(k - n + 1);
  };

  // Identifiability on this data (priors add information: only entries without one matter).
  res.identifiability = ReduceRegressor(A, set.names, set.name);
  bool unresolved = false;
  for (const std::string& d : res.identifiability.dependent)
    unresolved = unresolved || !options.priors.count(d);
  for (const std::string& d : res.identifiability.no_effect)
    unresolved = unresolved || !options.priors.count(d);

  auto solve = [&](const Eigen::VectorXd& w, Eigen::VectorXd& x, Eigen::MatrixXd* cov) -> bool {
    Eigen::MatrixXd Aw = w.asDiagonal() * A;
    Eigen::VectorXd bw = w.asDiagonal() * b;
    // Priors as extra rows (x_i - mean) / std.
    std::vector<std::pair<int, std::pair<double, double>>> pr;
    for (const auto& [name, prior] : options.priors) pr.push_back({set.IndexOf(name), prior});
    Eigen::MatrixXd Af(N + pr.size(), p);
    Eigen::VectorXd bf(N + pr.size());
    Af.topRows(N) = Aw;
    bf.head(N) = bw;
    for (size_t k = 0; k < pr.size(); ++k) {
      Af.row(N + k).setZero();
      Af(N + k, pr[k].first) = 1.0 / pr[k].second.second;
      bf[N + k] = pr[k].second.first / pr[k].second.second;
    }
    ceres::Problem problem;
    x = set.to_standard.cols() ? Eigen::VectorXd(Eigen::VectorXd::Zero(p)) : x;
    for (int k = 0; k < p; ++k) x[k] = values[base_set.IndexOf(set.names[k])];
    problem.AddResidualBlock(new LinearResiduals(Af, bf), nullptr, x.data());
    for (int k = 0; k < p; ++k) problem.SetParameterLowerBound(x.data(), k, 0.0);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 50;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      res.message = summary.message;
      return false;
    }
    if (cov) {
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;  // drop directions below min_reciprocal_condition_number
      ceres::Covariance covariance(co);
      std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
      cov->resize(p, p);
      if (!covariance.Compute(blocks, &problem) ||
          !covariance.GetCovarianceBlock(x.data(), x.data(), cov->data())) {
        cov->setConstant(NAN);
      }
    }
    return true;
  };

  // Pass 1: ordinary least squares; its residuals set the weights of pass 2.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(N), x(p);
  if (!solve(w, x, nullptr)) {
    res.status = FitStatus::kSolverFailure;
    return res;
  }
  std::map<int, double> ss;
  std::map<int, int> count;
  Eigen::VectorXd r = A * x - b;
  for (int i = 0; i < N; ++i) {
    ss[kind[i]] += r[i] * r[i];
    count[kind[i]] += 1;
  }
  if (options.weighted) {
    for (int i = 0; i < N; ++i) {
      const double sd = std::sqrt(ss[kind[i]] / count[kind[i]]);
      w[i] = sd > 0.0 ? 1.0 / sd : 1.0;
    }
  }
  Eigen::MatrixXd cov;
  if (!solve(w, x, &cov)) {
    res.status = FitStatus::kSolverFailure;
    return res;
  }
  r = A * x - b;
  const Eigen::VectorXd rw = w.asDiagonal() * r;
  res.residuals = rw;
  ss.clear();
  count.clear();
  for (int i = 0; i < N; ++i) {
    ss[kind[i]] += r[i] * r[i];
    count[kind[i]] += 1;
  }
  for (const auto& [k, s] : ss) res.residual_rms[kind_name(k)] = std::sqrt(s / count[k]);
  // Variance: the weighted residual variance, inflated by the integrated autocorrelation of the
  // residuals (filtering and differentiation correlate neighbouring rows of one kind).
  const double dof = std::max(1, N - p);
  const double sigma2 = rw.squaredNorm() / dof;
  double tau_int = 1.0;
  {
    std::map<int, std::vector<double>> series;
    for (int i = 0; i < N; ++i) series[kind[i]].push_back(rw[i]);
    double weighted = 0.0, total = 0.0;
    for (const auto& [k, v] : series) {
      const int m = static_cast<int>(v.size());
      double c0 = 0.0;
      for (double e : v) c0 += e * e;
      double t = 1.0;
      for (int lag = 1; lag <= std::min(options.max_lag, m - 1); ++lag) {
        double c = 0.0;
        for (int j = 0; j + lag < m; ++j) c += v[j] * v[j + lag];
        const double rho = c0 > 0 ? c / c0 : 0.0;
        if (rho < 0.05) break;
        t += 2.0 * rho;
      }
      weighted += t * m;
      total += m;
    }
    tau_int = total > 0 ? weighted / total : 1.0;
  }
  res.inflation = tau_int;
  {
    // 1 - R² of each column regressed on the others.
    const Eigen::MatrixXd Aw = w.asDiagonal() * A;
    res.excitation.resize(p);
    for (int k = 0; k < p; ++k) {
      const double norm2 = Aw.col(k).squaredNorm();
      if (!(norm2 > 0.0)) {
        res.excitation[k] = 0.0;
        continue;
      }
      if (p == 1) {
        res.excitation[k] = 1.0;
        continue;
      }
      Eigen::MatrixXd others(N, p - 1);
      for (int j = 0, c = 0; j < p; ++j) {
        if (j != k) others.col(c++) = Aw.col(j);
      }
      const Eigen::VectorXd coef = others.colPivHouseholderQr().solve(Aw.col(k));
      res.excitation[k] = std::clamp((Aw.col(k) - others * coef).squaredNorm() / norm2, 0.0, 1.0);
    }
  }
  res.covariance = cov * sigma2 * tau_int;
  res.estimate = x;
  res.stddev = res.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  res.correlation = res.covariance;
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) {
      const double d = res.stddev[i] * res.stddev[j];
      res.correlation(i, j) = d > 0 ? res.covariance(i, j) / d : NAN;
    }
  }
  // Values of the identifiable combinations (with the std from the same covariance).
  for (const BaseCombination& c : res.identifiability.base) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
    for (const auto& [name, coef] : c.terms) g[set.IndexOf(name)] = coef;
    res.combination_value.push_back(g.dot(x));
    res.combination_std.push_back(std::sqrt(std::max(0.0, g.dot(res.covariance * g))));
  }
  res.full = values;
  for (int k = 0; k < p; ++k) res.full[base_set.IndexOf(set.names[k])] = x[k];
  if (unresolved) {
    res.status = FitStatus::kNotIdentifiable;
    std::string which;
    for (const auto& d : res.identifiability.dependent) which += (which.empty() ? "" : ", ") + d;
    for (const auto& d : res.identifiability.no_effect) which += (which.empty() ? "" : ", ") + d;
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
  os << "equation-error fit: " << rows << " rows, status " << ToString(status) << "\n";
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
      std::snprintf(buf, sizeof(buf), "  %-6s = %.6g +- %.3g (%.2f%%)\n", names[k].c_str(),
                    estimate[k], stddev[k],
                    estimate[k] != 0 ? 100.0 * stddev[k] / std::abs(estimate[k]) : NAN);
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

}  // namespace passivearm::identification
