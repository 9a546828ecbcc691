#include "passivearm/control/singularity_map.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/operational_coupling.hpp"
#include "passivearm/model/recursive_operational.hpp"

namespace passivearm {
namespace {

// All r-element subsets of {0..n-1}, in lexicographic order.
void Subsets(int n, int r, int start, std::vector<int>& current,
             std::vector<std::vector<int>>& out) {
  if (static_cast<int>(current.size()) == r) {
    out.push_back(current);
    return;
  }
  for (int k = start; k < n; ++k) {
    current.push_back(k);
    Subsets(n, r, k + 1, current, out);
    current.pop_back();
  }
}

}  // namespace

void SingularityMapOptions::Validate(const Model& model) const {
  Require(joint_grid >= 3 && joint_grid <= 4001, "joint_grid", "between 3 and 4001 points",
          joint_grid);
  Require(workspace_grid >= 3 && workspace_grid <= 4001, "workspace_grid",
          "between 3 and 4001 points", workspace_grid);
  Require(joint_a >= 0 && joint_a < model.dof(), "joint_a", "a joint of the chain", joint_a);
  Require(joint_b >= 0 && joint_b < model.dof() && joint_b != joint_a, "joint_b",
          "another joint of the chain", joint_b);
}

SingularityMap ComputeSingularityMap(const Model& model, const OperationalCoordinates& coordinates,
                                     const Vector& rest, const SingularityMapOptions& o) {
  o.Validate(model);
  const int n = model.dof(), r = model.num_active();
  Require(rest.size() == n, "rest", std::to_string(n) + " joint angles", rest.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SingularityMap map;
  map.coordinates = coordinates.Names();
  map.axis_a = Eigen::VectorXd::LinSpaced(o.joint_grid, -M_PI, M_PI);
  map.axis_b = map.axis_a;
  const bool two_link = n == 2;
  const double reach = two_link ? model.length(0) + model.length(1) : 0.0;
  if (two_link) {
    map.axis_x = Eigen::VectorXd::LinSpaced(o.workspace_grid, -reach, reach);
    map.axis_y = map.axis_x;
  }
  std::vector<std::vector<int>> subsets;
  std::vector<int> current;
  Subsets(n, r, 0, current, subsets);
  const Vector zero = Vector::Zero(n);
  for (const auto& subset : subsets) {
    CoordinateChoiceMap c;
    for (int k : subset) c.controlled.push_back(map.coordinates[k]);
    for (size_t k = 0; k < c.controlled.size(); ++k) c.name += (k ? "+" : "") + c.controlled[k];
    const IndexList controlled = CoordinateIndices(coordinates, c.controlled, r, "controlled");
    CouplingData data(model, controlled);
    RecursiveOperationalData recursive(model, coordinates, controlled);
    const Vector no_command = Vector::Zero(r);
    auto eval = [&](const Vector& q, double& det, double& measure, double& det_j,
                    double& recursive_measure) {
      const SingularityReport& s = EvaluateCoupling(model, coordinates, q, zero, 1e-9, &data);
      det_j = s.det_jacobian;
      det = s.det_coupling;  // NaN where J is singular
      measure = s.coupling_measure;
      // The recursion's measure depends on q alone (G and the n_r are responses to unit torques).
      recursive_measure =
          SolveOperationalTorques(model, q, zero, no_command, 0, &recursive) == RecursiveStatus::kOk
              ? recursive.coupling_measure
              : 0.0;
    };
    c.det_joint.resize(o.joint_grid, o.joint_grid);
    c.measure_joint.resize(o.joint_grid, o.joint_grid);
    c.det_j_joint.resize(o.joint_grid, o.joint_grid);
    c.recursive_measure_joint.resize(o.joint_grid, o.joint_grid);
    Vector q = rest;
    for (int i = 0; i < o.joint_grid; ++i) {
      for (int j = 0; j < o.joint_grid; ++j) {
        q[o.joint_a] = map.axis_a[i];
        q[o.joint_b] = map.axis_b[j];
        eval(q, c.det_joint(i, j), c.measure_joint(i, j), c.det_j_joint(i, j),
             c.recursive_measure_joint(i, j));
      }
    }
    if (two_link) {
      const double L1 = model.length(0), L2 = model.length(1);
      for (int e = 0; e < 2; ++e) {
        c.det_workspace[e].setConstant(o.workspace_grid, o.workspace_grid, nan);
        c.measure_workspace[e].setConstant(o.workspace_grid, o.workspace_grid, nan);
        c.det_j_workspace[e].setConstant(o.workspace_grid, o.workspace_grid, nan);
        c.recursive_measure_workspace[e].setConstant(o.workspace_grid, o.workspace_grid, nan);
        for (int i = 0; i < o.workspace_grid; ++i) {
          for (int j = 0; j < o.workspace_grid; ++j) {
            const double x = map.axis_x[i], y = map.axis_y[j];
            Vector2 angles;
            if (!TwoLinkAngles(L1, L2, x, y, e == 0, angles)) continue;
            const Vector qq = angles;
            eval(qq, c.det_workspace[e](i, j), c.measure_workspace[e](i, j),
                 c.det_j_workspace[e](i, j), c.recursive_measure_workspace[e](i, j));
          }
        }
      }
    }
    map.choices.push_back(std::move(c));
  }
  return map;
}

double TwoLinkSingularityCondition(const Model& model, double phi, double psi, bool y_controlled) {
  PASSIVEARM_CHECK(model.dof() == 2 && !model.is_active(1));
  Vector q(2);
  q << phi, psi;
  Matrix M;
  InertiaMatrix(model, q, M);
  const double M21 = M(1, 0), M22 = M(1, 1), L1 = model.length(0), L2 = model.length(1);
  if (y_controlled) return (M21 - M22) * L2 * std::cos(phi + psi) - M22 * L1 * std::cos(phi);
  return (M21 - M22) * L2 * std::sin(phi + psi) - M22 * L1 * std::sin(phi);
}

}  // namespace passivearm
