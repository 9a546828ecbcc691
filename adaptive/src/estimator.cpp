#include "passivearm/adaptive/estimator.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm::adaptive {

namespace {

// "m2", "mt" -> "m"; "JM1" -> "JM"; "mx2" -> "mx".
std::string Kind(const std::string& name) {
  size_t k = 0;
  while (k < name.size() && std::isalpha(static_cast<unsigned char>(name[k]))) ++k;
  std::string kind = name.substr(0, k);
  return kind == "mt" ? "m" : kind;
}

}  // namespace

ParameterBounds DefaultBounds(const Parametrization& set, const Eigen::VectorXd& start,
                              const std::vector<std::string>& all_names,
                              const Eigen::VectorXd& all_values) {
  const int p = set.size();
  Require(start.size() == p, "parameters", "a start value per adapted parameter", start.size());
  ParameterBounds b;
  b.lower.resize(p);
  b.upper.setConstant(p, INFINITY);
  b.scale.resize(p);
  for (int i = 0; i < p; ++i) {
    const std::string& name = set.names[i];
    const bool signed_entry = name.rfind("mx", 0) == 0 || name.rfind("my", 0) == 0;
    b.lower[i] = signed_entry ? -INFINITY : 0.0;
    double typical = 0.0;
    for (size_t j = 0; j < all_names.size() && j < static_cast<size_t>(all_values.size()); ++j) {
      if (Kind(all_names[j]) == Kind(name)) typical = std::max(typical, std::abs(all_values[j]));
    }
    b.scale[i] = std::abs(start[i]) > 0 ? std::abs(start[i]) : (typical > 0 ? typical : 1.0);
  }
  return b;
}

Estimator::Estimator(const ParamVector& start, const ParameterBounds& bounds,
                     double excitation_threshold)
    : start_(start),
      estimate_(start),
      bounds_(bounds),
      threshold_(excitation_threshold),
      p_(static_cast<int>(start.size())) {
  Require(p_ >= 1 && bounds.lower.size() == p_ && bounds.upper.size() == p_ &&
              bounds.scale.size() == p_,
          "parameters", "bounds and scales for each of the " + std::to_string(p_) + " entries",
          bounds.scale.size());
  for (int i = 0; i < p_; ++i) {
    Require(bounds.scale[i] > 0.0 && std::isfinite(bounds.scale[i]), "scale",
            "positive finite scales", bounds.scale[i]);
    Require(bounds.lower[i] <= bounds.upper[i], "bounds", "lower <= upper", bounds.lower[i]);
    Require(start[i] >= bounds.lower[i] && start[i] <= bounds.upper[i], "parameters",
            "start values within the bounds", start[i]);
  }
  Require(std::isfinite(excitation_threshold) && excitation_threshold >= 0.0,
          "excitation_threshold", "a torque >= 0 N m", excitation_threshold);
  xi_ = estimate_.cwiseQuotient(bounds_.scale);
  phi_n_.setZero(kMaxJoints, p_);
  e_.setZero(kMaxJoints);
}

void Estimator::Reset() {
  estimate_ = start_;
  xi_ = estimate_.cwiseQuotient(bounds_.scale);
  excitation_ = 0.0;
}

bool Estimator::Update(const RegressorMatrix& phi, const Vector& y, JointMask rows, double dt) {
  PASSIVEARM_CHECK(phi.cols() == p_ && y.size() == phi.rows());
  int m = 0;
  for (int i = 0; i < phi.rows(); ++i) {
    if (!((rows >> i) & 1u)) continue;
    phi_n_.row(m) = phi.row(i).cwiseProduct(bounds_.scale.transpose());
    e_[m] = y[i] - phi.row(i).dot(estimate_);
    ++m;
  }
  excitation_ = m ? phi_n_.topRows(m).norm() : 0.0;
  if (m == 0 || !(excitation_ >= threshold_) || !std::isfinite(excitation_) ||
      !e_.head(m).allFinite()) {
    return false;
  }
  Step(m, dt);
  // Projection onto the bounds.
  for (int i = 0; i < p_; ++i) {
    estimate_[i] = std::clamp(xi_[i] * bounds_.scale[i], bounds_.lower[i], bounds_.upper[i]);
    xi_[i] = estimate_[i] / bounds_.scale[i];
  }
  return true;
}

}  // namespace passivearm::adaptive
