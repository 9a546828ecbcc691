// A ChainDescription as an Orocos KDL 1.5 chain, for the tests against KDL and the KDL peer of
// bench_controller (built only where Debian's liborocos-kdl-dev is: PASSIVEARM_WITH_KDL).
#pragma once

#include <kdl/chain.hpp>

#include "passivearm/model/chain_description.hpp"
#include "peer_chain.hpp"

namespace passivearm::testing {

// Each link as two segments: a revolute joint about z carrying the link's inertia in the
// joint's own frame (identity tip, so there is no doubt which frame the inertia is in), then a
// fixed segment out to the next joint. The payload is a point mass in one more fixed segment.
// KDL's joints carry no rotor and no friction here: the caller adds J_M q̈ and D q̇.
inline KDL::Chain KdlChainOf(const ChainDescription& d) {
  KDL::Chain chain;
  for (const LinkDescription& l : d.links) {
    const double I = InertiaCom(l);
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::Identity(),
                     KDL::RigidBodyInertia(l.mass, KDL::Vector(ComAlong(l), l.com_across, 0.0),
                                           KDL::RotationalInertia(I, I, I, 0.0, 0.0, 0.0))));
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(l.length, 0, 0))));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(),
                                KDL::RigidBodyInertia(d.tip_mass)));
  return chain;
}

}  // namespace passivearm::testing
