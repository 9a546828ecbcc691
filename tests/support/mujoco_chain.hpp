// A ChainDescription as a MuJoCo 2.2 model, for the tests against MuJoCo (built only where
// Debian's libmujoco-dev is: PASSIVEARM_WITH_MUJOCO).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/types.hpp"
#include "peer_chain.hpp"
#include "scratch_directory.hpp"

namespace passivearm::testing {

// The chain in MJCF: nested bodies on z hinges with the rotor as armature and D as damping,
// each link's inertial at its centre of mass, the payload a point mass in a welded body at the
// tip, where the site "tip" is. A joint in `held` has no hinge: its body is welded to the one
// before at the angle `held_angle[i]` (a brake holding it there).
inline std::string ChainXml(const ChainDescription& d, JointMask held = 0,
                            const Vector& held_angle = Vector()) {
  auto num = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  std::string xml = "<mujoco>\n  <compiler angle=\"radian\"/>\n  <option gravity=\"" +
                    num(d.gravity.x()) + " " + num(d.gravity.y()) + " 0\"/>\n  <worldbody>\n";
  double previous_length = 0.0;
  for (size_t i = 0; i < d.links.size(); ++i) {
    const LinkDescription& l = d.links[i];
    const JointDescription& j = d.joints[i];
    const std::string I = num(InertiaCom(l));
    xml += "<body pos=\"" + num(previous_length) + " 0 0\"";
    if ((held >> i) & 1u) {
      xml += " euler=\"0 0 " + num(held_angle[static_cast<int>(i)]) + "\">";
    } else {
      xml += "><joint type=\"hinge\" axis=\"0 0 1\" armature=\"" + num(j.rotor_inertia) +
             "\" damping=\"" + num(j.viscous) + "\"/>";
    }
    xml += "<inertial pos=\"" + num(ComAlong(l)) + " " + num(l.com_across) + " 0\" mass=\"" +
           num(l.mass) + "\" diaginertia=\"" + I + " " + I + " " + I + "\"/>\n";
    previous_length = l.length;
  }
  xml += "<body pos=\"" + num(previous_length) + " 0 0\"><inertial pos=\"0 0 0\" mass=\"" +
         num(d.tip_mass) + "\" diaginertia=\"0 0 0\"/><site name=\"tip\"/></body>\n";
  for (size_t i = 0; i < d.links.size(); ++i) xml += "</body>";
  xml += "\n  </worldbody>\n</mujoco>\n";
  return xml;
}

// A loaded MuJoCo model and its data, freed together.
class MujocoChain {
 public:
  explicit MujocoChain(const std::string& xml) {
    const std::string path = ScratchPath("chain.xml").string();
    std::ofstream(path) << xml;
    char error[1000] = "";
    model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    if (!model_) throw std::runtime_error(std::string("MuJoCo: ") + error);
    data_ = mj_makeData(model_);
    tip_ = mj_name2id(model_, mjOBJ_SITE, "tip");
  }
  ~MujocoChain() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoChain(const MujocoChain&) = delete;
  MujocoChain& operator=(const MujocoChain&) = delete;

  mjModel* model() { return model_; }
  mjData* data() { return data_; }
  int tip() const { return tip_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int tip_ = -1;
};

}  // namespace passivearm::testing
