// PID on the controlled coordinates (eq. 15): a = ÿ_d + K_v ė + K_p e + K_i ∫e, with diagonal
// gains, a bounded integrator and conditional integration (anti-windup: the integral does not
// grow while the torque is saturated).
#pragma once

#include <limits>
#include <vector>

#include "passivearm/model/types.hpp"

namespace passivearm {

struct PidGains {
  Vector kp, kv, ki;  // one entry per controlled coordinate

  // The paper's triple pole at -λ for each of r coordinates: K_v = 3λ, K_p = 3λ², K_i = λ³, so
  // that ë + K_v ė + K_p e + K_i ∫e = 0 (eq. 16) has characteristic polynomial (s + λ)³.
  static PidGains TriplePole(double lambda, int r);
  // Explicit gains; empty vectors fall back to TriplePole(lambda). Throws InvalidInput naming
  // "kp", "kv" or "ki" for a wrong size or a negative entry.
  static PidGains FromOptions(double lambda, int r, const std::vector<double>& kp,
                              const std::vector<double>& kv, const std::vector<double>& ki);
};

class PidLaw {
 public:
  PidLaw() = default;
  PidLaw(const PidGains& gains, double integral_limit);

  // Commanded acceleration for errors e = y_d - y, ė = ẏ_d - ẏ and feed-forward ÿ_d, after the
  // integrator has advanced by e dt. The advance is pending until Commit().
  void Command(const Vector& e, const Vector& edot, const Vector& feedforward, double dt,
               Vector& a);
  // Accept the pending integrator advance (call when the torque was not saturated).
  void Commit() { CopyEntries(pending_, integral_); }
  void Reset();

  const Vector& integral() const { return integral_; }
  // Bumpless transfer: start from a given integral (size r).
  void SetIntegral(const Vector& integral) { integral_ = pending_ = integral; }
  const PidGains& gains() const { return gains_; }
  int size() const { return static_cast<int>(gains_.kp.size()); }

 private:
  PidGains gains_;
  double integral_limit_ = std::numeric_limits<double>::infinity();
  Vector integral_, pending_;
};

}  // namespace passivearm
