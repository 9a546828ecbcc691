#include "passivearm/model/base_parameters.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "passivearm/model/error.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/regressor.hpp"

namespace passivearm {
namespace {

std::string FormatCoefficient(double c) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", c);
  return buf;
}

}  // namespace

void BaseParameterOptions::Validate() const {
  Require(samples >= 1, "samples", "at least 1", samples);
  Require(max_velocity > 0.0, "max_velocity", "a value > 0", max_velocity);
  Require(max_acceleration > 0.0, "max_acceleration", "a value > 0", max_acceleration);
  Require(rank_tolerance > 0.0 && rank_tolerance < 1.0, "rank_tolerance", "a value in (0, 1)",
          rank_tolerance);
  Require(coefficient_tolerance >= 0.0, "coefficient_tolerance", "a value >= 0",
          coefficient_tolerance);
}

std::string BaseCombination::ToString() const {
  std::string s;
  for (size_t k = 0; k < terms.size(); ++k) {
    const double c = terms[k].second;
    if (k == 0) {
      s += (c == 1.0 ? "" : FormatCoefficient(c) + " ") + terms[k].first;
    } else {
      s += (c < 0 ? " - " : " + ");
      const double a = std::abs(c);
      s += (a == 1.0 ? "" : FormatCoefficient(a) + " ") + terms[k].first;
    }
  }
  return s;
}

std::string BaseParameterReport::ToString() const {
  std::ostringstream os;
  os << "parametrization: " << parametrization << " (" << num_params << " entries)\n";
  os << "rank: " << rank << " of " << num_params << ", condition number " << condition_number
     << "\n";
  os << "identifiable combinations:\n";
  for (const auto& b : base) os << "  " << b.ToString() << "\n";
  if (!dependent.empty()) {
    os << "identifiable only inside a combination above:";
    for (const auto& d : dependent) os << " " << d;
    os << "\n";
  }
  if (!no_effect.empty()) {
    os << "no effect on the dynamics (not identifiable):";
    for (const auto& d : no_effect) os << " " << d;
    os << "\n";
  }
  return os.str();
}

BaseParameterReport ReduceRegressor(const Eigen::MatrixXd& W, const std::vector<std::string>& names,
                                    const std::string& parametrization,
                                    const BaseParameterOptions& options) {
  options.Validate();
  const int p = static_cast<int>(W.cols());
  Require(static_cast<int>(names.size()) == p, "names", std::to_string(p) + " names", names.size());
  BaseParameterReport rep;
  rep.parametrization = parametrization;
  rep.num_params = p;
  rep.names = names;

  // Unit-norm columns so the rank decision does not depend on units; zero columns apart.
  Eigen::VectorXd scale = W.colwise().norm().transpose();
  const double largest = scale.maxCoeff();
  std::vector<int> live;
  for (int c = 0; c < p; ++c) {
    if (scale[c] > 1e-12 * std::max(largest, 1e-300)) {
      live.push_back(c);
    } else {
      rep.no_effect.push_back(names[c]);
    }
  }
  const int nl = static_cast<int>(live.size());
  Eigen::MatrixXd Ws(W.rows(), nl);
  for (int k = 0; k < nl; ++k) Ws.col(k) = W.col(live[k]) / scale[live[k]];

  if (nl == 0) {
    // Nothing has an effect: no combination is identifiable.
    rep.base_map = Eigen::MatrixXd::Zero(0, p);
    rep.null_space = Eigen::MatrixXd::Identity(p, p);
    return rep;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ws);
  qr.setThreshold(options.rank_tolerance);
  const int rank = static_cast<int>(qr.rank());
  rep.rank = rank;
  const Eigen::MatrixXd R = qr.matrixR()
                                .topLeftCorner(std::min<Eigen::Index>(nl, W.rows()), nl)
                                .triangularView<Eigen::Upper>();
  const auto perm = qr.colsPermutation().indices();
  const Eigen::MatrixXd R11 = R.topLeftCorner(rank, rank).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R12 = R.topRightCorner(rank, nl - rank);
  // Ws_D = Ws_B Ks; in original units W_D = W_B K with K = S_B Ks S_D^-1.
  Eigen::MatrixXd K(rank, nl - rank);
  if (rank > 0 && nl > rank) {
    K = R11.triangularView<Eigen::Upper>().solve(R12);
  }
  if (rank > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(R11);
    const auto& sv = svd.singularValues();
    rep.condition_number = sv[0] / sv[rank - 1];
  }
  rep.base_map = Eigen::MatrixXd::Zero(rank, p);
  rep.null_space = Eigen::MatrixXd::Zero(p, p - rank);
  int null_col = 0;
  for (int k = 0; k < rank; ++k) {
    const int ck = live[perm[k]];
    BaseCombination comb;
    comb.terms.emplace_back(names[ck], 1.0);
    rep.base_map(k, ck) = 1.0;
    for (int d = 0; d < nl - rank; ++d) {
      const int cd = live[perm[rank + d]];
      // Full precision here: only the text (FormatCoefficient, 6 digits) rounds.
      const double coef = K(k, d) * scale[cd] / scale[ck];
      if (std::abs(K(k, d)) <= options.coefficient_tolerance) continue;
      comb.terms.emplace_back(names[cd], coef);
      rep.base_map(k, cd) = coef;
    }
    rep.base.push_back(comb);
  }
  for (int d = 0; d < nl - rank; ++d) {
    const int cd = live[perm[rank + d]];
    rep.dependent.push_back(names[cd]);
    rep.null_space(cd, null_col) = 1.0;
    for (int k = 0; k < rank; ++k) {
      rep.null_space(live[perm[k]], null_col) = -rep.base_map(k, cd);
    }
    ++null_col;
  }
  for (const auto& nm : rep.no_effect) {
    for (int c = 0; c < p; ++c) {
      if (names[c] == nm) rep.null_space(c, null_col++) = 1.0;
    }
  }
  PASSIVEARM_CHECK(null_col == p - rank);
  return rep;
}

BaseParameterReport ComputeBaseParameters(const Model& model, const Parametrization& set,
                                          const BaseParameterOptions& options) {
  options.Validate();
  const int n = model.dof();
  Require(set.to_standard.rows() == model.num_params(), "parametrization",
          std::to_string(model.num_params()) + " standard rows", set.to_standard.rows());
  Random rng(options.seed);
  Eigen::MatrixXd W(n * options.samples, set.size());
  RegressorMatrix Y;
  Vector q(n), qd(n), qdd(n);
  for (int s = 0; s < options.samples; ++s) {
    for (int i = 0; i < n; ++i) {
      q[i] = rng.Uniform(-M_PI, M_PI);
      qd[i] = rng.Uniform(-options.max_velocity, options.max_velocity);
      qdd[i] = rng.Uniform(-options.max_acceleration, options.max_acceleration);
    }
    Regressor(model, q, qd, qdd, Y);
    W.middleRows(s * n, n) = Y * set.to_standard;
  }
  return ReduceRegressor(W, set.names, set.name, options);
}

}  // namespace passivearm
