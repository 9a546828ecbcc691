// A benchmark's ratio to a peer, measured in the same run: the two timed back to back, pair after
// pair, and the median of the pairs' ratios taken. This machine's speed drifts by up to 1.5x
// between seconds, so times taken apart would carry the drift into the ratio.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace passivearm::bench {

// Seconds taken by one call of `work`.
template <typename Work>
double Seconds(Work&& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The median of `v` (its middle element for an odd count), reordering it.
inline double Median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct PairedTimes {
  double ratio = 0.0;  // median over the pairs of time(peer) / time(ours)
  double ours = 0.0;   // s, median
  double peer = 0.0;   // s, median
};

// `pairs` pairs of `ours` then `peer`, each call timed; `prepare` runs untimed before `ours`.
template <typename Prepare, typename Ours, typename Peer>
PairedTimes TimePairs(int pairs, Prepare&& prepare, Ours&& ours, Peer&& peer) {
  std::vector<double> ratio(pairs), a(pairs), b(pairs);
  for (int k = 0; k < pairs; ++k) {
    prepare();
    a[k] = Seconds(ours);
    b[k] = Seconds(peer);
    ratio[k] = b[k] / a[k];
  }
  return {Median(ratio), Median(a), Median(b)};
}

template <typename Ours, typename Peer>
PairedTimes TimePairs(int pairs, Ours&& ours, Peer&& peer) {
  return TimePairs(
      pairs, [] {}, ours, peer);
}

}  // namespace passivearm::bench
