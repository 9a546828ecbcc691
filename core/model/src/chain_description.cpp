#include "passivearm/model/chain_description.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

void ValidateStiction(const StictionDescription& st, double coulomb,
                      const std::string& stiction_field, const std::string& coulomb_field) {
  // g(q̇) falls to the sliding level while sliding: it must stay > 0 (ż divides by it).
  Require(std::isfinite(coulomb) && coulomb > 0.0, coulomb_field,
          "a sliding level > 0 N m on a joint with stiction", coulomb);
  const std::string f = stiction_field + ".";
  Require(std::isfinite(st.static_torque) && st.static_torque >= coulomb, f + "static",
          "a static level >= the sliding level (" + NumberText(coulomb) + " N m)",
          st.static_torque);
  Require(std::isfinite(st.stribeck_velocity) && st.stribeck_velocity > 0.0,
          f + "stribeck_velocity", "a velocity > 0 rad/s", st.stribeck_velocity);
  Require(std::isfinite(st.stiffness) && st.stiffness > 0.0, f + "stiffness",
          "a stiffness > 0 N m/rad", st.stiffness);
  Require(std::isfinite(st.damping) && st.damping >= 0.0, f + "damping", "a damping >= 0 N m s/rad",
          st.damping);
}

ChainDescription PaperArm(double tip_mass) {
  ChainDescription d;
  d.links = {LinkDescription{2.0, 0.3, {}, 0.0, {}}, LinkDescription{1.0, 0.3, {}, 0.0, {}}};
  d.joints = {JointDescription{true, 0.24, 2.2, 0.0, std::nullopt},
              JointDescription{false, 0.0, 0.0, 0.0, std::nullopt}};
  d.tip_mass = tip_mass;
  return d;
}

ChainDescription UniformChain(const std::vector<bool>& active, double mass, double length) {
  ChainDescription d;
  for (bool a : active) {
    d.links.push_back(LinkDescription{mass, length, {}, 0.0, {}});
    d.joints.push_back(JointDescription{a, 0.0, 0.0, 0.0, std::nullopt});
  }
  return d;
}

}  // namespace passivearm
