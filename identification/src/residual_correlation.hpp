// How far correlated residuals inflate a least-squares fit's variance, shared by equation error
// (filtering and differentiation correlate neighbouring rows) and output error (the model's
// error drifts smoothly over a shooting window). Private to identification.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace passivearm::identification {

// The variance factor of residuals `r`. Residual i belongs to series `series[i]` (the residuals
// of a series, in order, are neighbours in time; no lag crosses from one series to another) and
// to pool `pool[i]` (series alike enough to share one autocorrelation, e.g. one joint's shooting
// windows). Per pool, ρ_k is the lag-k products within its series over their squares, and the
// pool's factor its integrated autocorrelation 1 + 2 Σ_k ρ_k, summed up to the first lag (at most
// `max_lag`) where ρ_k < 0.05; the pools' factors are averaged by their sizes. 1 for residuals
// without correlation. Pooling matters for short series: one 200-sample window's ρ_k alone
// scatters by about 0.1, so the lag where its sum stops would move at random.
double CorrelationInflation(const Eigen::VectorXd& r, const std::vector<int>& series,
                            const std::vector<int>& pool, int max_lag);

}  // namespace passivearm::identification
