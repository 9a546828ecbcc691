#include "passivearm/model/chain_description.hpp"

namespace passivearm {

ChainDescription PaperArm(double tip_mass) {
  ChainDescription d;
  d.links = {LinkDescription{2.0, 0.3, {}, 0.0, {}}, LinkDescription{1.0, 0.3, {}, 0.0, {}}};
  d.joints = {JointDescription{true, 0.24, 2.2, 0.0}, JointDescription{false, 0.0, 0.0, 0.0}};
  d.tip_mass = tip_mass;
  return d;
}

ChainDescription UniformChain(const std::vector<bool>& active, double mass, double length) {
  ChainDescription d;
  for (bool a : active) {
    d.links.push_back(LinkDescription{mass, length, {}, 0.0, {}});
    d.joints.push_back(JointDescription{a, 0.0, 0.0, 0.0});
  }
  return d;
}

}  // namespace passivearm
