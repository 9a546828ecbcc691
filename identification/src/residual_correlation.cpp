#include "residual_correlation.hpp"

#include <algorithm>
#include <map>

namespace passivearm::identification {

double CorrelationInflation(const Eigen::VectorXd& r, const std::vector<int>& series,
                            const std::vector<int>& pool, int max_lag) {
  // pool -> series -> residuals in order.
  std::map<int, std::map<int, std::vector<double>>> pools;
  for (int i = 0; i < static_cast<int>(r.size()); ++i) pools[pool[i]][series[i]].push_back(r[i]);
  double weighted = 0.0, total = 0.0;
  for (const auto& [p, members] : pools) {
    double c0 = 0.0;
    int size = 0, longest = 0;
    for (const auto& [s, v] : members) {
      for (double e : v) c0 += e * e;
      size += static_cast<int>(v.size());
      longest = std::max(longest, static_cast<int>(v.size()));
    }
    double t = 1.0;
    for (int lag = 1; lag <= std::min(max_lag, longest - 1); ++lag) {
      double c = 0.0;
      for (const auto& [s, v] : members) {
        for (int j = 0; j + lag < static_cast<int>(v.size()); ++j) c += v[j] * v[j + lag];
      }
      const double rho = c0 > 0 ? c / c0 : 0.0;
      if (rho < 0.05) break;
      t += 2.0 * rho;
    }
    weighted += t * size;
    total += size;
  }
  return total > 0 ? weighted / total : 1.0;
}

}  // namespace passivearm::identification
