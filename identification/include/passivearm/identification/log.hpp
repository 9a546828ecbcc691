// A recorded run in memory, as identification sees it: only what an arm records.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>

namespace passivearm::identification {

struct IdentificationLog {
  std::string name;      // for messages (usually the file name)
  Eigen::VectorXd time;  // s, increasing
  Eigen::MatrixXd q;     // N x n measured joint angles, rad
  Eigen::MatrixXd tau;   // N x n commanded torque (held over [t_k, t_k+1)), N m
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> brake;  // N x n, 1 = engaged

  // Throws InvalidInput("<name>: ...") for mismatched lengths, NaN, non-increasing time or a
  // joint count other than n.
  void Validate(int n) const;
};

// The samples before and from time t (for holding back a log's final share for validation).
// Both parts are named "<name> [before|from] t".
std::pair<IdentificationLog, IdentificationLog> SplitAtTime(const IdentificationLog& log, double t);

}  // namespace passivearm::identification
