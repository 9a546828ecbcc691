// Random chains for the tests against peer libraries (KDL, MuJoCo), and the description's
// defaults spelt out, as a peer's model needs every value explicit.
#pragma once

#include "passivearm/model/chain_description.hpp"
#include "random_chain.hpp"

namespace passivearm::testing {

// RandomChain's, without Coulomb friction (neither peer has the regularised C φ(q̇ / v_s);
// viscous D q̇ stays).
inline ChainDescription PeerChain(Random& rng, int n, bool gravity) {
  ChainDescription d = RandomChain(rng, n, gravity);
  for (JointDescription& j : d.joints) j.coulomb = 0.0;
  return d;
}

// A link's centre of mass along it and its inertia about that centre, defaults resolved
// (chain_description.hpp: halfway, a uniform rod's m L² / 12).
inline double ComAlong(const LinkDescription& l) { return l.com_along.value_or(0.5 * l.length); }
inline double InertiaCom(const LinkDescription& l) {
  return l.inertia_com.value_or(l.mass * l.length * l.length / 12.0);
}

}  // namespace passivearm::testing
