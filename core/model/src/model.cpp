#include "passivearm/model/model.hpp"

#include <cmath>
#include <string>

#include "passivearm/model/error.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {
namespace {

std::string LinkField(int i, const char* name) {
  return "links[" + std::to_string(i) + "]." + name;
}
std::string JointField(int i, const char* name) {
  return "joints[" + std::to_string(i) + "]." + name;
}

void RequireFinite(double v, const std::string& field) {
  Require(std::isfinite(v), field, "a finite number", v);
}

void RequireNonNegative(double v, const std::string& field) {
  RequireFinite(v, field);
  Require(v >= 0.0, field, "a value >= 0", v);
}

}  // namespace

Model Model::FromDescription(const ChainDescription& d, bool sequential_release) {
  const int n = static_cast<int>(d.links.size());
  Require(n >= 2 && n <= kMaxJoints, "links",
          "between 2 and " + std::to_string(kMaxJoints) + " links", n);
  Require(static_cast<int>(d.joints.size()) == n, "joints",
          std::to_string(n) + " joints (one per link)", d.joints.size());
  for (int i = 0; i < n; ++i) {
    const LinkDescription& l = d.links[i];
    RequireNonNegative(l.mass, LinkField(i, "mass"));
    RequireFinite(l.length, LinkField(i, "length"));
    Require(l.length > 0.0, LinkField(i, "length"), "a length > 0", l.length);
    if (l.com_along) RequireFinite(*l.com_along, LinkField(i, "com_along"));
    RequireFinite(l.com_across, LinkField(i, "com_across"));
    if (l.inertia_com) RequireNonNegative(*l.inertia_com, LinkField(i, "inertia_com"));
    const JointDescription& j = d.joints[i];
    RequireNonNegative(j.rotor_inertia, JointField(i, "rotor_inertia"));
    RequireNonNegative(j.viscous, JointField(i, "viscous"));
    RequireNonNegative(j.coulomb, JointField(i, "coulomb"));
    if (j.stiction)
      ValidateStiction(*j.stiction, j.coulomb, JointField(i, "stiction"), JointField(i, "coulomb"));
  }
  RequireNonNegative(d.tip_mass, "tip_mass");
  RequireFinite(d.gravity.x(), "gravity[0]");
  RequireFinite(d.gravity.y(), "gravity[1]");
  RequireFinite(d.coulomb_smoothing_velocity, "coulomb_smoothing_velocity");
  Require(d.coulomb_smoothing_velocity > 0.0, "coulomb_smoothing_velocity", "a velocity > 0",
          d.coulomb_smoothing_velocity);

  int r = 0;
  for (const auto& j : d.joints) r += j.active ? 1 : 0;
  Require(r >= 1, "joints", "at least one active joint", "none");
  // The operational and joint-space laws need as many actuators as passive joints.
  Require(sequential_release || r >= n - r, "joints",
          "at least as many active as passive joints (r >= n - r), r = " + std::to_string(r) +
              ", n - r = " + std::to_string(n - r),
          "r < n - r (allowed only for point-to-point control with sequential release)");

  Model m;
  m.dof_ = n;
  m.active_mask_.resize(n);
  m.active_joints_.resize(r);
  m.passive_joints_.resize(n - r);
  m.lengths_.resize(n);
  int ia = 0, ip = 0;
  for (int i = 0; i < n; ++i) {
    m.active_mask_[i] = d.joints[i].active ? 1 : 0;
    if (d.joints[i].active) {
      m.active_joints_[ia++] = i;
    } else {
      m.passive_joints_[ip++] = i;
    }
    m.lengths_[i] = d.links[i].length;
  }
  m.gravity_ = d.gravity;
  m.has_gravity_ = d.gravity.x() != 0.0 || d.gravity.y() != 0.0;
  m.coulomb_smoothing_velocity_ = d.coulomb_smoothing_velocity;
  m.coulomb_shape_ = d.coulomb_shape;
  for (int i = 0; i < n; ++i) {
    if (d.joints[i].stiction) {
      m.stiction_joints_ |= JointMask{1} << i;
      m.stiction_[i] = *d.joints[i].stiction;
    }
  }
  m.theta_ = StandardParametersOf(d);
  m.FormTwoLinkSums();
  return m;
}

void Model::FormTwoLinkSums() {
  two_link_sums_ = TwoLinkSums{};
  if (dof_ != 2) return;
  const auto at = [this](int joint, StandardParam p) { return theta_[StandardIndex(joint, p)]; };
  const double L1 = lengths_[0];
  const double m2 = at(1, StandardParam::kMass), I2 = at(1, StandardParam::kInertia);
  TwoLinkSums& k = two_link_sums_;
  k.hx = at(1, StandardParam::kMomentX);
  k.hy = at(1, StandardParam::kMomentY);
  k.l1_hx = L1 * k.hx;
  k.l1_hy = L1 * k.hy;
  k.i2 = I2;
  const double rest1 = at(0, StandardParam::kInertia) + m2 * L1 * L1;
  const double rotor1 = at(0, StandardParam::kRotor), rotor2 = at(1, StandardParam::kRotor);
  k.m11_rest[0] = rest1 + (I2 + rotor1);
  k.m11_rest[1] = rest1 + (I2 + 0.0);
  k.m22[0] = I2 + rotor2;
  k.m22[1] = I2 + 0.0;
  k.g1_x = at(0, StandardParam::kMomentX) + m2 * L1;
  k.g1_y = at(0, StandardParam::kMomentY);
}

Model Model::WithTheta(const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  Require(theta.size() == num_params(), "theta", std::to_string(num_params()) + " entries",
          theta.size());
  for (int k = 0; k < theta.size(); ++k) {
    if (!std::isfinite(theta[k]))
      ThrowExpected("theta." + StandardParameterName(k), "a finite number", theta[k]);
  }
  Model copy = *this;
  copy.theta_ = theta;
  copy.FormTwoLinkSums();
  return copy;
}

Model Model::WithCoulombSmoothing(double velocity) const {
  Require(std::isfinite(velocity) && velocity > 0.0, "coulomb_smoothing_velocity", "a velocity > 0",
          velocity);
  Model copy = *this;
  copy.coulomb_smoothing_velocity_ = velocity;
  return copy;
}

}  // namespace passivearm
