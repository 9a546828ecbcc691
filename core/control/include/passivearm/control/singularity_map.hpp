// Maps of the dynamic singularity (paper §5.3, Fig. 8): det(M2 H1) and the normalised coupling
// measure on a grid over two joints and, for a 2-link arm, over the workspace, for every
// choice of controlled coordinates.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"

namespace passivearm {

struct SingularityMapOptions {
  int joint_grid = 241;          // points per joint axis over [-π, π]
  int workspace_grid = 201;      // points per workspace axis over [-reach, reach]
  int joint_a = 0, joint_b = 1;  // the two joints varied (0-based); others stay at `rest`
  void Validate(const Model& model) const;  // throws InvalidInput naming the field
};

struct CoordinateChoiceMap {
  std::vector<std::string> controlled;  // e.g. {"y"}
  std::string name;                     // e.g. "y" or "x+theta"
  // joint_grid x joint_grid (a rows, b columns). det_j is det J; det_m2h1 · det_j has the same
  // zeros as det_m2h1 but no pole at kinematic singularities (where det_m2h1 ~ 1/sin ψ).
  // recursive_*: the measure of the recursive eq. 14 (controller.algorithm: recursive,
  // recursive_operational.hpp), which needs no J: 0 where its gain G is singular, defined where
  // J is singular too.
  Eigen::MatrixXd det_joint, measure_joint, det_j_joint, recursive_measure_joint;
  // Workspace (2-link arms only): [elbow][x index, y index]; NaN outside reach or where J is
  // singular (the recursive measure: outside reach only). elbow 0: ψ > 0, elbow 1: ψ < 0.
  Eigen::MatrixXd det_workspace[2], measure_workspace[2], det_j_workspace[2];
  Eigen::MatrixXd recursive_measure_workspace[2];
};

struct SingularityMap {
  Eigen::VectorXd axis_a, axis_b;  // joint angles, rad
  Eigen::VectorXd axis_x, axis_y;  // m (empty unless 2 links)
  std::vector<std::string> coordinates;
  std::vector<CoordinateChoiceMap> choices;
};

// `rest`: the angles of the joints that are not varied (size n).
SingularityMap ComputeSingularityMap(const Model& model, const OperationalCoordinates& coordinates,
                                     const Vector& rest, const SingularityMapOptions& options);

// For a 2-link arm whose joint 2 is passive, with y controlled (x compensating) det(M2 H1) = 0
// exactly where (M21 - M22) L2 cos(φ + ψ) = M22 L1 cos φ; with x controlled, the same with sin.
// Returns the left minus the right side (its zero set is the singular curve).
double TwoLinkSingularityCondition(const Model& model, double phi, double psi, bool y_controlled);

}  // namespace passivearm
