// Random chains and states for property tests.
#pragma once

#include <vector>

#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm::testing {

// A chain of n links with random lengths, masses, centres of mass, inertias, friction and an
// active/passive pattern with r >= n - r (at least one passive joint when n_passive >= 0 is
// not forced). With gravity, a random in-plane gravity vector.
inline ChainDescription RandomChain(Random& rng, int n, bool gravity, int num_passive = -1) {
  ChainDescription d;
  if (num_passive < 0) num_passive = static_cast<int>(rng.Uniform() * (n / 2 + 1));
  if (num_passive > n / 2) num_passive = n / 2;
  std::vector<bool> active(n, true);
  int placed = 0;
  while (placed < num_passive) {
    const int j = static_cast<int>(rng.Uniform() * n);
    if (active[j]) {
      active[j] = false;
      ++placed;
    }
  }
  for (int i = 0; i < n; ++i) {
    LinkDescription l;
    l.mass = rng.Uniform(0.3, 2.5);
    l.length = rng.Uniform(0.15, 0.5);
    l.com_along = rng.Uniform(0.1, 0.9) * l.length;
    l.com_across = rng.Uniform(-0.05, 0.05);
    l.inertia_com = l.mass * l.length * l.length * rng.Uniform(0.02, 0.12);
    d.links.push_back(l);
    JointDescription j;
    j.active = active[i];
    j.rotor_inertia = rng.Uniform(0.0, 0.3);
    j.viscous = rng.Uniform(0.0, 2.0);
    j.coulomb = rng.Uniform(0.0, 0.5);
    d.joints.push_back(j);
  }
  d.tip_mass = rng.Uniform(0.0, 0.8);
  d.coulomb_smoothing_velocity = 0.05;
  if (gravity) d.gravity = Vector2(rng.Normal(0.0, 5.0), rng.Normal(-9.81, 1.0));
  return d;
}

inline Vector RandomVector(Random& rng, int n, double bound) {
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = rng.Uniform(-bound, bound);
  return v;
}

// A uniform chain of n active joints with no mass, inertia or rotor anywhere: every inertia
// the forward dynamics pivots on is zero.
inline Model MasslessChain(int n) {
  const Model model = Model::FromDescription(UniformChain(std::vector<bool>(n, true)));
  ParamVector theta = model.theta();
  for (int i = 0; i < n; ++i) {
    theta[StandardIndex(i, StandardParam::kInertia)] = 0.0;
    theta[StandardIndex(i, StandardParam::kMass)] = 0.0;
    theta[StandardIndex(i, StandardParam::kMomentX)] = 0.0;
    theta[StandardIndex(i, StandardParam::kRotor)] = 0.0;
  }
  return model.WithTheta(theta);
}

}  // namespace passivearm::testing
