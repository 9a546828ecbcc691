// A recorded run in memory, as identification sees it: only what an arm records.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace passivearm::identification {

// How a logged torque relates to the motion: a commanded torque is held by the drive over
// [t_k, t_{k+1}) (a zero-order hold); a measured torque (a sensor, or a motor's reported current)
// is a sample of a continuous signal at t_k.
enum class TorqueTiming { kHeld, kSampled };
const char* ToString(TorqueTiming timing);

struct IdentificationLog {
  std::string name;      // for messages (usually the file name)
  Eigen::VectorXd time;  // s, increasing within each segment
  Eigen::MatrixXd q;     // N x n measured joint angles, rad
  Eigen::MatrixXd tau;   // N x n torque, N m (see `timing`)
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> brake;  // N x n, 1 = engaged
  TorqueTiming timing = TorqueTiming::kHeld;
  // Recording segment of each sample (e.g. one per imported file, each with its own clock):
  // non-decreasing, nothing is filtered or differentiated across a change. Empty: one segment.
  Eigen::VectorXi segment;

  // Throws InvalidInput("<name>: ...") for mismatched lengths, NaN, time not increasing within
  // a segment, a decreasing segment index or a joint count other than n.
  void Validate(int n) const;
  int SegmentOf(Eigen::Index k) const { return segment.size() ? segment[k] : 0; }
};

// The samples before and from time t (for holding back a log's final share for validation).
// Both parts are named "<name> [before|from] t".
std::pair<IdentificationLog, IdentificationLog> SplitAtTime(const IdentificationLog& log, double t);

// The final `share` in (0, 1) of every segment's duration held back: (the rest, the held-back
// part), named "<name> [before final S]" and "<name> [final S]".
std::pair<IdentificationLog, IdentificationLog> HoldOutFinalShare(const IdentificationLog& log,
                                                                  double share);

// The segment indices that occur in the log, in order.
std::vector<int> SegmentsOf(const IdentificationLog& log);

// (the log without segment `segment`, that segment alone), named "<name> [without segment S]"
// and "<name> [segment S]" (for cross-validation over recordings).
std::pair<IdentificationLog, IdentificationLog> SplitOffSegment(const IdentificationLog& log,
                                                                int segment);

}  // namespace passivearm::identification
