#include "passivearm/model/per_joint.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

void ValidatePerJoint(const std::vector<double>& values, int n, const std::string& field,
                      double minimum, bool strict, const std::string& what) {
  Require(values.empty() || values.size() == 1 || static_cast<int>(values.size()) == n, field,
          "0, 1 or " + std::to_string(n) + " entries", values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    const bool ok = std::isfinite(v) && (strict ? v > minimum : v >= minimum);
    Require(ok, field + "[" + std::to_string(i) + "]", what, v);
  }
}

// Fills `out` in place: returning a bounded vector by value trips a false -Wstringop-overflow
// in GCC 12.
void ExpandPerJoint(const std::vector<double>& values, int n, double fallback, Vector& out) {
  out.setConstant(n, fallback);
  for (int i = 0; i < n; ++i) {
    if (values.size() == 1) {
      out[i] = values[0];
    } else if (static_cast<int>(values.size()) == n) {
      out[i] = values[i];
    }
  }
}

}  // namespace passivearm
