#include "passivearm/identification/log.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "passivearm/model/error.hpp"

namespace passivearm::identification {

const char* ToString(TorqueTiming timing) {
  return timing == TorqueTiming::kHeld ? "held" : "sampled";
}

void IdentificationLog::Validate(int n) const {
  const Eigen::Index N = time.size();
  auto fail = [&](const std::string& what) { throw InvalidInput("log", name + ": " + what); };
  if (N < 10) fail("expected at least 10 samples, got " + std::to_string(N));
  if (q.rows() != N || tau.rows() != N || brake.rows() != N) {
    fail("expected " + std::to_string(N) +
         " samples in /measured/q, /control/tau and /control/brake like /time, got " +
         std::to_string(q.rows()) + ", " + std::to_string(tau.rows()) + ", " +
         std::to_string(brake.rows()));
  }
  if (segment.size() != 0 && segment.size() != N) {
    fail("expected " + std::to_string(N) + " segment indices like /time, got " +
         std::to_string(segment.size()));
  }
  if (q.cols() != n || tau.cols() != n || brake.cols() != n) {
    fail("expected " + std::to_string(n) + " joints like the model, got " +
         std::to_string(q.cols()));
  }
  for (Eigen::Index k = 0; k < N; ++k) {
    const char* bad = !std::isfinite(time[k])   ? "time"
                      : !q.row(k).allFinite()   ? "joint angle (/measured/q)"
                      : !tau.row(k).allFinite() ? "torque"
                                                : nullptr;
    if (bad) {
      fail(std::string("expected finite samples, got NaN or Inf in the ") + bad + " at sample " +
           std::to_string(k) + " (t = " + NumberText(time[k]) + " s)");
    }
    if (k > 0 && SegmentOf(k) < SegmentOf(k - 1)) {
      fail("expected non-decreasing segment indices, got " + std::to_string(SegmentOf(k)) +
           " after " + std::to_string(SegmentOf(k - 1)) + " at sample " + std::to_string(k));
    }
    if (k > 0 && SegmentOf(k) == SegmentOf(k - 1) && !(time[k] > time[k - 1])) {
      fail("expected increasing time, got t = " + NumberText(time[k]) + " s after " +
           NumberText(time[k - 1]) + " at sample " + std::to_string(k));
    }
  }
}

std::pair<IdentificationLog, IdentificationLog> SplitAtTime(const IdentificationLog& log,
                                                            double t) {
  Eigen::Index k = 0;
  while (k < log.time.size() && log.time[k] < t) ++k;
  auto part = [&](Eigen::Index from, Eigen::Index count, const std::string& tag) {
    IdentificationLog p;
    p.name = log.name + " [" + tag + " " + NumberText(t) + " s]";
    p.time = log.time.segment(from, count);
    p.q = log.q.middleRows(from, count);
    p.tau = log.tau.middleRows(from, count);
    p.brake = log.brake.middleRows(from, count);
    p.timing = log.timing;
    if (log.segment.size()) p.segment = log.segment.segment(from, count);
    return p;
  };
  return {part(0, k, "before"), part(k, log.time.size() - k, "from")};
}

namespace {

// The samples of `log` where keep[k] == which, in order, named `name`.
IdentificationLog Rows(const IdentificationLog& log, const std::vector<char>& keep, bool which,
                       const std::string& name) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index k = 0; k < log.time.size(); ++k) {
    if ((keep[k] != 0) == which) idx.push_back(k);
  }
  const Eigen::Index M = static_cast<Eigen::Index>(idx.size());
  IdentificationLog p;
  p.name = name;
  p.time.resize(M);
  p.q.resize(M, log.q.cols());
  p.tau.resize(M, log.tau.cols());
  p.brake.resize(M, log.brake.cols());
  if (log.segment.size()) p.segment.resize(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    p.time[j] = log.time[idx[j]];
    p.q.row(j) = log.q.row(idx[j]);
    p.tau.row(j) = log.tau.row(idx[j]);
    p.brake.row(j) = log.brake.row(idx[j]);
    if (log.segment.size()) p.segment[j] = log.segment[idx[j]];
  }
  p.timing = log.timing;
  return p;
}

}  // namespace

std::pair<IdentificationLog, IdentificationLog> HoldOutFinalShare(const IdentificationLog& log,
                                                                  double share) {
  const Eigen::Index N = log.time.size();
  std::vector<char> held(N, 0);
  for (Eigen::Index first = 0; first < N;) {
    Eigen::Index last = first;
    while (last + 1 < N && log.SegmentOf(last + 1) == log.SegmentOf(first)) ++last;
    const double t = log.time[last] - share * (log.time[last] - log.time[first]);
    for (Eigen::Index k = first; k <= last; ++k) held[k] = log.time[k] >= t;
    first = last + 1;
  }
  const std::string tag = " " + NumberText(share) + "]";
  return {Rows(log, held, false, log.name + " [before final" + tag),
          Rows(log, held, true, log.name + " [final" + tag)};
}

std::vector<int> SegmentsOf(const IdentificationLog& log) {
  std::vector<int> out;
  for (Eigen::Index k = 0; k < log.time.size(); ++k) {
    if (out.empty() || out.back() != log.SegmentOf(k)) out.push_back(log.SegmentOf(k));
  }
  return out;
}

std::pair<IdentificationLog, IdentificationLog> SplitOffSegment(const IdentificationLog& log,
                                                                int segment) {
  std::vector<char> in(log.time.size(), 0);
  for (Eigen::Index k = 0; k < log.time.size(); ++k) in[k] = log.SegmentOf(k) == segment;
  const std::string tag = " segment " + std::to_string(segment) + "]";
  return {Rows(log, in, false, log.name + " [without" + tag),
          Rows(log, in, true, log.name + " [" + tag.substr(1))};
}

}  // namespace passivearm::identification
