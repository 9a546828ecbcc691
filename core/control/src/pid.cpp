#include "passivearm/control/pid.hpp"

#include <algorithm>
#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

Vector FromList(const std::vector<double>& values, const char* field, int r, double fallback) {
  if (values.empty()) return Vector::Constant(r, fallback);
  Require(static_cast<int>(values.size()) == r, field,
          std::to_string(r) + " entries (one per controlled coordinate)", values.size());
  Vector v(r);
  for (int k = 0; k < r; ++k) {
    Require(std::isfinite(values[k]) && values[k] >= 0.0,
            std::string(field) + "[" + std::to_string(k) + "]", "a finite gain >= 0", values[k]);
    v[k] = values[k];
  }
  return v;
}

}  // namespace

PidGains PidGains::TriplePole(double lambda, int r) {
  Require(std::isfinite(lambda) && lambda > 0.0, "pole", "a pole magnitude > 0 rad/s", lambda);
  PidGains g;
  g.kv = Vector::Constant(r, 3.0 * lambda);
  g.kp = Vector::Constant(r, 3.0 * lambda * lambda);
  g.ki = Vector::Constant(r, lambda * lambda * lambda);
  return g;
}

PidGains PidGains::FromOptions(double lambda, int r, const std::vector<double>& kp,
                               const std::vector<double>& kv, const std::vector<double>& ki) {
  const PidGains tp = TriplePole(lambda, r);
  PidGains g;
  g.kp = FromList(kp, "kp", r, tp.kp[0]);
  g.kv = FromList(kv, "kv", r, tp.kv[0]);
  g.ki = FromList(ki, "ki", r, tp.ki[0]);
  return g;
}

PidLaw::PidLaw(const PidGains& gains, double integral_limit)
    : gains_(gains), integral_limit_(integral_limit) {
  Require(integral_limit > 0.0, "integral_limit", "a bound > 0", integral_limit);
  Reset();
}

void PidLaw::Reset() {
  integral_.setZero(gains_.kp.size());
  pending_ = integral_;
}

void PidLaw::Command(const Vector& e, const Vector& edot, const Vector& feedforward, double dt,
                     Vector& a) {
  const int r = size();
  a.resize(r);
  for (int k = 0; k < r; ++k) {
    pending_[k] = std::clamp(integral_[k] + e[k] * dt, -integral_limit_, integral_limit_);
    a[k] =
        feedforward[k] + gains_.kv[k] * edot[k] + gains_.kp[k] * e[k] + gains_.ki[k] * pending_[k];
  }
}

}  // namespace passivearm
