// A peer for the benchmarks, built only where Debian's libmujoco-dev is installed
// (PASSIVEARM_WITH_MUJOCO): the paper's arm as a MuJoCo 2.2 model, and the Fig. 5a law and loop
// as a MuJoCo user writes them — mj_forward, the dense inertia from mj_fullM, the bias
// qfrc_bias − qfrc_passive, the tip Jacobian from mj_jacSite, the tip's drift acceleration from
// mj_objectAcceleration at q̈ = 0, eq. 14 for y as a 2 x 2 solve — and MuJoCo's own RK4 at
// 1 ms for the plant. Uniform rods: inertia m l² / 12 about the centre (a tiny axial one, which
// a planar arm never feels), the rotor as joint armature, D1 as joint damping.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "closed_form_arm.hpp"
#include "peer_law.hpp"  // tests/support

namespace passivearm::bench {

// A MuJoCo model from MJCF text (written to a scratch file: MuJoCo 2.2 loads from paths).
inline mjModel* LoadMujocoModel(const std::string& xml, const std::string& name) {
  const std::string path = "/tmp/passivearm_bench_" + name + ".xml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fputs(xml.c_str(), f);
  std::fclose(f);
  char error[512] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!model) throw std::runtime_error(std::string("MuJoCo: ") + error);
  return model;
}

// A loaded model with its data and the site "tip", owned and freed together.
class MujocoModelWithTip {
 public:
  MujocoModelWithTip(const std::string& xml, const std::string& name)
      : model_(LoadMujocoModel(xml, name)),
        data_(mj_makeData(model_)),
        tip_(mj_name2id(model_, mjOBJ_SITE, "tip")) {}
  ~MujocoModelWithTip() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoModelWithTip(const MujocoModelWithTip&) = delete;
  MujocoModelWithTip& operator=(const MujocoModelWithTip&) = delete;

 protected:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int tip_ = -1;
};

class MujocoArm : private MujocoModelWithTip {
 public:
  MujocoArm()
      : MujocoModelWithTip(R"(<mujoco>
  <option timestep="0.001" integrator="RK4" gravity="0 0 0"/>
  <worldbody>
    <body name="link1">
      <joint name="q1" type="hinge" axis="0 0 1" armature="0.24" damping="2.2"/>
      <inertial pos="0.15 0 0" mass="2" diaginertia="1e-6 0.015 0.015"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="q2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.15 0 0" mass="1" diaginertia="1e-6 0.0075 0.0075"/>
        <site name="tip" pos="0.3 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="q1"/></actuator>
</mujoco>
)",
                           "arm") {}

  mjData* data() { return data_; }

  // The tip at (0.4, 0) with ψ > 0, at rest.
  void Reset() {
    mj_resetData(model_, data_);
    ClosedFormArm::StartAngles(data_->qpos);
  }

  // Eq. 14 for y with the commanded ÿ = a at the current state: joint 1's torque.
  double Law(double a) {
    mj_forward(model_, data_);
    mj_fullM(model_, M_, data_->qM);
    mj_jacSite(model_, data_, jacp_, nullptr, tip_);
    // The drift (J̇ q̇)_y: the tip's acceleration with q̈ = 0.
    const double qacc[2] = {data_->qacc[0], data_->qacc[1]};
    data_->qacc[0] = data_->qacc[1] = 0.0;
    mj_rnePostConstraint(model_, data_);
    double acc[6];
    mj_objectAcceleration(model_, data_, mjOBJ_SITE, tip_, acc, 0);
    data_->qacc[0] = qacc[0];
    data_->qacc[1] = qacc[1];
    const double drift = acc[4];  // (rot, lin): linear y
    const double b1 = data_->qfrc_bias[0] - data_->qfrc_passive[0];
    const double b2 = data_->qfrc_bias[1] - data_->qfrc_passive[1];
    const double jy1 = jacp_[2], jy2 = jacp_[3];  // row y of the 3 x 2 Jacobian
    const double r1 = a - drift, r2 = -b2, det = jy1 * M_[3] - jy2 * M_[2];
    const double qdd1 = (M_[3] * r1 - jy2 * r2) / det, qdd2 = (jy1 * r2 - M_[2] * r1) / det;
    return M_[0] * qdd1 + M_[1] * qdd2 + b1;
  }

  double TipY() const { return data_->site_xpos[3 * tip_ + 1]; }
  double TipYRate() const { return jacp_[2] * data_->qvel[0] + jacp_[3] * data_->qvel[1]; }

  // The 10 s Fig. 5a loop: law every 2 ms (PID of the triple pole at -10 rad/s), two RK4 steps
  // of 1 ms under the held torque. Returns the final tip y.
  double RunFig5a(double duration) {
    Reset();
    const double T = 0.002, y_goal = 0.05;
    double integral = 0.0;
    const long samples = std::lround(duration / T);
    for (long k = 0; k < samples; ++k) {
      mj_kinematics(model_, data_);
      mj_comPos(model_, data_);
      const double y = TipY();
      mj_jacSite(model_, data_, jacp_, nullptr, tip_);
      const double e = y_goal - y, edot = -TipYRate();
      integral += e * (k > 0 ? T : 0.0);
      data_->ctrl[0] = Law(300.0 * e + 30.0 * edot + 1000.0 * integral);
      mj_step(model_, data_);
      mj_step(model_, data_);
    }
    mj_kinematics(model_, data_);
    return TipY();
  }

 private:
  double M_[4] = {}, jacp_[6] = {};
};

// A horizontal chain of n uniform rods (1 kg, 0.3 m; UniformChain's) and eq. 14 as a MuJoCo
// user writes it for any controlled set of tip x, y, θ and joint angles: mj_forward, mj_fullM, the
// tip Jacobian, the tip's drift from mj_objectAcceleration at q̈ = 0, then the stacked system of
// tests/support/peer_law.hpp.
class MujocoChain : private MujocoModelWithTip {
 public:
  // `active[i]`: joint i is actuated. `controlled`: the coordinates, -1 for x, -2 for y, -3
  // for θ, j >= 0 for joint j's angle, as many as active joints (peer_law.hpp).
  MujocoChain(const std::vector<bool>& active, const std::vector<int>& controlled)
      : MujocoModelWithTip(ChainXml(static_cast<int>(active.size())),
                           "chain" + std::to_string(active.size())),
        n_(static_cast<int>(active.size())),
        active_(active),
        controlled_(controlled) {}

  // n uniform rods in a row, each on a hinge, the tip site at the last one's end.
  static std::string ChainXml(int n) {
    std::string xml = "<mujoco>\n  <option timestep=\"0.001\" gravity=\"0 0 0\"/>\n  <worldbody>\n";
    for (int i = 0; i < n; ++i) {
      xml += "<body pos=\"" + std::string(i == 0 ? "0" : "0.3") + " 0 0\">" +
             "<joint type=\"hinge\" axis=\"0 0 1\"/>" +
             "<inertial pos=\"0.15 0 0\" mass=\"1\" diaginertia=\"1e-6 0.0075 0.0075\"/>";
    }
    xml += "<site name=\"tip\" pos=\"0.3 0 0\"/>";
    for (int i = 0; i < n; ++i) xml += "</body>";
    xml += "\n  </worldbody>\n</mujoco>\n";
    return xml;
  }

  void SetState(const double* q, const double* qd) {
    for (int i = 0; i < n_; ++i) {
      data_->qpos[i] = q[i];
      data_->qvel[i] = qd[i];
      data_->qacc[i] = 0.0;
    }
  }

  // The active joints' torques (in joint order) for the commanded accelerations `a`.
  void Law(const double* a, double* tau) {
    const int n = n_;
    mj_forward(model_, data_);
    mj_fullM(model_, M_, data_->qM);
    mj_jacSite(model_, data_, jacp_, nullptr, tip_);
    for (int i = 0; i < n; ++i) qacc_[i] = data_->qacc[i], data_->qacc[i] = 0.0;
    mj_rnePostConstraint(model_, data_);
    double acc[6];
    mj_objectAcceleration(model_, data_, mjOBJ_SITE, tip_, acc, 0);
    for (int i = 0; i < n; ++i) data_->qacc[i] = qacc_[i];
    double b[8];
    for (int i = 0; i < n; ++i) b[i] = data_->qfrc_bias[i] - data_->qfrc_passive[i];
    testing::StackedLawTorques(n, active_, controlled_, M_, b, jacp_, acc + 3, a, tau);
  }

 private:
  int n_;
  std::vector<bool> active_;
  std::vector<int> controlled_;
  double M_[64] = {}, jacp_[24] = {}, qacc_[8] = {};
};

}  // namespace passivearm::bench
