// The dynamics regressor: Y(q, q̇, q̈) θ = M(q) q̈ + b(q, q̇) on every row, active and passive,
// for the standard inertial set θ (parameters.hpp). Another parametrisation π with
// θ = offset + T π has regressor Y T and known part Y offset.
#pragma once

#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// Y is n x 7n; only the structure of `model` is used (θ is not read).
void Regressor(const Model& model, const Eigen::Ref<const Vector>& q,
               const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
               RegressorMatrix& Y);

}  // namespace passivearm
