#include "passivearm/model/parameters.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "passivearm/model/error.hpp"

namespace passivearm {

std::string StandardParameterName(int index) {
  static const char* const kNames[kParamsPerJoint] = {"m", "mx", "my", "I", "JM", "D", "C"};
  PASSIVEARM_CHECK(index >= 0);
  return std::string(kNames[index % kParamsPerJoint]) + std::to_string(index / kParamsPerJoint + 1);
}

Eigen::VectorXd StandardParametersOf(const ChainDescription& d) {
  const int n = static_cast<int>(d.links.size());
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(kParamsPerJoint * n);
  for (int i = 0; i < n; ++i) {
    const LinkDescription& l = d.links[i];
    const double cx = l.com_along.value_or(0.5 * l.length);
    const double cy = l.com_across;
    const double ic = l.inertia_com.value_or(l.mass * l.length * l.length / 12.0);
    theta[StandardIndex(i, StandardParam::kMass)] = l.mass;
    theta[StandardIndex(i, StandardParam::kMomentX)] = l.mass * cx;
    theta[StandardIndex(i, StandardParam::kMomentY)] = l.mass * cy;
    theta[StandardIndex(i, StandardParam::kInertia)] = ic + l.mass * (cx * cx + cy * cy);
    if (i < static_cast<int>(d.joints.size())) {
      theta[StandardIndex(i, StandardParam::kRotor)] = d.joints[i].rotor_inertia;
      theta[StandardIndex(i, StandardParam::kViscous)] = d.joints[i].viscous;
      theta[StandardIndex(i, StandardParam::kCoulomb)] = d.joints[i].coulomb;
    }
  }
  if (n > 0) {
    const double L = d.links[n - 1].length;
    theta[StandardIndex(n - 1, StandardParam::kMass)] += d.tip_mass;
    theta[StandardIndex(n - 1, StandardParam::kMomentX)] += d.tip_mass * L;
    theta[StandardIndex(n - 1, StandardParam::kInertia)] += d.tip_mass * L * L;
  }
  return theta;
}

std::string PhysicalViolation(const Eigen::VectorXd& theta) {
  const int n = static_cast<int>(theta.size()) / kParamsPerJoint;
  char buf[160];
  for (int i = 0; i < n; ++i) {
    const double m = theta[StandardIndex(i, StandardParam::kMass)];
    const double mx = theta[StandardIndex(i, StandardParam::kMomentX)];
    const double my = theta[StandardIndex(i, StandardParam::kMomentY)];
    const double I = theta[StandardIndex(i, StandardParam::kInertia)];
    const double first = mx * mx + my * my;
    if (!(m > 0.0) && !(m == 0.0 && first == 0.0 && I >= 0.0)) {
      std::snprintf(buf, sizeof(buf), "link %d: mass %.6g kg", i + 1, m);
      return buf;
    }
    // The inertia about the centre of mass, I - (mx² + my²) / m, relative to I's scale.
    const double ic = m > 0.0 ? I - first / m : I;
    if (ic < -1e-12 * std::max(1.0, std::abs(I))) {
      std::snprintf(buf, sizeof(buf), "link %d: inertia about the centre of mass %.6g kg m^2",
                    i + 1, ic);
      return buf;
    }
    for (StandardParam k :
         {StandardParam::kRotor, StandardParam::kViscous, StandardParam::kCoulomb}) {
      const double v = theta[StandardIndex(i, k)];
      if (v < 0.0) {
        std::snprintf(buf, sizeof(buf), "joint %d: %s = %.6g", i + 1,
                      StandardParameterName(StandardIndex(i, k)).c_str(), v);
        return buf;
      }
    }
  }
  return "";
}

ChainDescription DescriptionOfStandard(const ChainDescription& structure,
                                       const Eigen::VectorXd& theta) {
  const int n = static_cast<int>(structure.links.size());
  Require(theta.size() == kParamsPerJoint * n, "theta",
          std::to_string(kParamsPerJoint * n) + " standard entries", theta.size());
  const std::string why = PhysicalViolation(theta);
  if (!why.empty()) {
    throw InvalidInput("theta", "expected physically consistent parameters, got " + why);
  }
  ChainDescription d = structure;
  d.tip_mass = 0.0;
  for (int i = 0; i < n; ++i) {
    LinkDescription& l = d.links[i];
    const double m = theta[StandardIndex(i, StandardParam::kMass)];
    const double mx = theta[StandardIndex(i, StandardParam::kMomentX)];
    const double my = theta[StandardIndex(i, StandardParam::kMomentY)];
    const double I = theta[StandardIndex(i, StandardParam::kInertia)];
    l.mass = m;
    l.com_along = m > 0.0 ? mx / m : 0.0;
    l.com_across = m > 0.0 ? my / m : 0.0;
    l.inertia_com = std::max(0.0, m > 0.0 ? I - (mx * mx + my * my) / m : I);
    d.joints[i].rotor_inertia = theta[StandardIndex(i, StandardParam::kRotor)];
    d.joints[i].viscous = theta[StandardIndex(i, StandardParam::kViscous)];
    d.joints[i].coulomb = theta[StandardIndex(i, StandardParam::kCoulomb)];
  }
  return d;
}

int Parametrization::IndexOf(const std::string& entry) const {
  auto it = std::find(names.begin(), names.end(), entry);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

Parametrization StandardSet(int dof) {
  Parametrization p;
  p.name = "standard";
  const int np = kParamsPerJoint * dof;
  for (int k = 0; k < np; ++k) p.names.push_back(StandardParameterName(k));
  p.to_standard = Eigen::MatrixXd::Identity(np, np);
  p.offset = Eigen::VectorXd::Zero(np);
  return p;
}

Parametrization RodStructuredSet(const Model& model) {
  const int n = model.dof();
  Parametrization p;
  p.name = "rod";
  const char* const groups[] = {"m", "JM", "D", "C"};
  for (const char* g : groups) {
    for (int i = 0; i < n; ++i) p.names.push_back(std::string(g) + std::to_string(i + 1));
  }
  p.names.push_back("mt");
  p.to_standard = Eigen::MatrixXd::Zero(kParamsPerJoint * n, 4 * n + 1);
  p.offset = Eigen::VectorXd::Zero(kParamsPerJoint * n);
  for (int i = 0; i < n; ++i) {
    const double L = model.length(i);
    p.to_standard(StandardIndex(i, StandardParam::kMass), i) = 1.0;
    p.to_standard(StandardIndex(i, StandardParam::kMomentX), i) = 0.5 * L;
    p.to_standard(StandardIndex(i, StandardParam::kInertia), i) = L * L / 3.0;
    p.to_standard(StandardIndex(i, StandardParam::kRotor), n + i) = 1.0;
    p.to_standard(StandardIndex(i, StandardParam::kViscous), 2 * n + i) = 1.0;
    p.to_standard(StandardIndex(i, StandardParam::kCoulomb), 3 * n + i) = 1.0;
  }
  const double Ln = model.length(n - 1);
  p.to_standard(StandardIndex(n - 1, StandardParam::kMass), 4 * n) = 1.0;
  p.to_standard(StandardIndex(n - 1, StandardParam::kMomentX), 4 * n) = Ln;
  p.to_standard(StandardIndex(n - 1, StandardParam::kInertia), 4 * n) = Ln * Ln;
  return p;
}

Eigen::VectorXd RodParametersOf(const ChainDescription& d) {
  const int n = static_cast<int>(d.links.size());
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(4 * n + 1);
  for (int i = 0; i < n; ++i) {
    const LinkDescription& l = d.links[i];
    const std::string field = "links[" + std::to_string(i) + "]";
    const bool rod =
        (!l.com_along || std::abs(*l.com_along - 0.5 * l.length) < 1e-12) && l.com_across == 0.0 &&
        (!l.inertia_com || std::abs(*l.inertia_com - l.mass * l.length * l.length / 12.0) < 1e-12);
    Require(rod, field, "a uniform rod (default com and inertia) for the rod-structured set",
            "a link with its own com or inertia");
    pi[i] = l.mass;
    pi[n + i] = d.joints[i].rotor_inertia;
    pi[2 * n + i] = d.joints[i].viscous;
    pi[3 * n + i] = d.joints[i].coulomb;
  }
  pi[4 * n] = d.tip_mass;
  return pi;
}

Eigen::VectorXd ParametersOfTheta(const Parametrization& set, const Eigen::VectorXd& theta) {
  Require(theta.size() == set.offset.size(), "theta",
          std::to_string(set.offset.size()) + " standard parameters", theta.size());
  const Eigen::VectorXd target = theta - set.offset;
  const Eigen::VectorXd pi = set.to_standard.colPivHouseholderQr().solve(target);
  const double residual = (set.to_standard * pi - target).norm();
  Require(residual <= 1e-9 * (1.0 + theta.norm()), "theta",
          "parameters the " + set.name + " set expresses",
          "a residual of " + NumberText(residual, 6) + " (a link the set cannot describe)");
  return pi;
}

Parametrization SelectParameters(const Parametrization& base, const Eigen::VectorXd& values,
                                 const std::vector<std::string>& free) {
  Require(values.size() == base.size(), "values", std::to_string(base.size()) + " entries",
          values.size());
  std::vector<int> idx;
  for (const std::string& f : free) {
    const int k = base.IndexOf(f);
    if (k < 0) {
      std::string known;
      for (const auto& n : base.names) known += (known.empty() ? "" : ", ") + n;
      ThrowExpected("params", "one of " + known, f);
    }
    Require(std::find(idx.begin(), idx.end(), k) == idx.end(), "params",
            "each parameter named once", f);
    idx.push_back(k);
  }
  Parametrization p;
  p.name = base.name;
  Eigen::VectorXd fixed = values;
  p.to_standard.resize(base.to_standard.rows(), static_cast<int>(idx.size()));
  for (size_t c = 0; c < idx.size(); ++c) {
    p.names.push_back(base.names[idx[c]]);
    p.to_standard.col(static_cast<int>(c)) = base.to_standard.col(idx[c]);
    fixed[idx[c]] = 0.0;
  }
  p.offset = base.offset + base.to_standard * fixed;
  return p;
}

}  // namespace passivearm
