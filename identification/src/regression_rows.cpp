#include "passivearm/identification/regression_rows.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "passivearm/error.hpp"

namespace passivearm::identification {

void FilterOptions::Validate(double sample_time) const {
  Require(std::isfinite(cutoff) && cutoff > 0.0 && cutoff < 0.5 / sample_time, "cutoff",
          "a frequency in (0, " + std::to_string(0.5 / sample_time) + ") Hz", cutoff);
  Require(edge >= -1, "edge", "a sample count >= 0 (or -1 for the default)", edge);
  Require(decimate >= 1, "decimate", "a factor >= 1", decimate);
  Require(reversal_guard >= -1, "reversal_guard", "a sample count >= 0 (or -1 for the default)",
          reversal_guard);
}

namespace {

// One pass of a second-order Butterworth low-pass (bilinear transform).
Eigen::VectorXd Biquad(const Eigen::VectorXd& x, double cutoff, double T) {
  const double K = std::tan(M_PI * cutoff * T), K2 = K * K, s2 = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + s2 * K + K2);
  const double b0 = K2 * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (K2 - 1) * norm, a2 = (1 - s2 * K + K2) * norm;
  Eigen::VectorXd y(x.size());
  // Start at steady state on the first value.
  double x1 = x[0], x2 = x[0], y1 = x[0], y2 = x[0];
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double v = b0 * x[k] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1, x1 = x[k], y2 = y1, y1 = v;
    y[k] = v;
  }
  return y;
}

}  // namespace

Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff, double T) {
  const Eigen::Index N = x.size();
  const Eigen::Index pad = std::min<Eigen::Index>(
      N - 1, static_cast<Eigen::Index>(std::ceil(3.0 / (2 * M_PI * cutoff * T))) * 3);
  Eigen::VectorXd ext(N + 2 * pad);
  for (Eigen::Index k = 0; k < pad; ++k) {
    ext[k] = 2 * x[0] - x[pad - k];  // odd reflection at the start
    ext[N + pad + k] = 2 * x[N - 1] - x[N - 2 - k];
  }
  ext.segment(pad, N) = x;
  Eigen::VectorXd f = Biquad(ext, cutoff, T);
  f.reverseInPlace();
  f = Biquad(f, cutoff, T);
  f.reverseInPlace();
  return f.segment(pad, N);
}

namespace {

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The double integral G(t) = ∫∫ τ of a held signal (τ_k over [t_k, t_{k+1}), the first value
// before t_0 and the last after t_{N-1}), in long double: the second differences of G that give
// the averaged torque cancel most of its digits.
class HeldIntegral {
 public:
  HeldIntegral(const Eigen::VectorXd& t, const Eigen::VectorXd& tau) : t_(t), tau_(tau) {
    const Eigen::Index N = t.size();
    F_.resize(N);
    G_.resize(N);
    F_[0] = G_[0] = 0.0L;
    for (Eigen::Index k = 0; k + 1 < N; ++k) {
      const long double h = static_cast<long double>(t[k + 1]) - t[k];
      F_[k + 1] = F_[k] + tau[k] * h;
      G_[k + 1] = G_[k] + F_[k] * h + 0.5L * tau[k] * h * h;
    }
  }
  // `hint` is a sample index near t (updated), for a forward sweep in O(1) per call.
  long double operator()(double t, Eigen::Index& hint) const {
    const Eigen::Index N = t_.size();
    while (hint + 1 < N && t_[hint + 1] <= t) ++hint;
    while (hint > 0 && t_[hint] > t) --hint;
    const long double s = static_cast<long double>(t) - t_[hint];
    return G_[hint] + F_[hint] * s + 0.5L * tau_[hint] * s * s;
  }

 private:
  const Eigen::VectorXd& t_;
  const Eigen::VectorXd& tau_;
  std::vector<long double> F_, G_;
};

// Four-point Lagrange interpolation of column x (samples at t) at time u, within [first, last].
double Interpolate(const Eigen::VectorXd& t, const Eigen::VectorXd& x, Eigen::Index first,
                   Eigen::Index last, double u, Eigen::Index& hint) {
  while (hint + 1 < last && t[hint + 1] <= u) ++hint;
  const Eigen::Index a = std::clamp<Eigen::Index>(hint - 1, first, std::max(first, last - 3));
  double v = 0.0;
  for (Eigen::Index i = a; i < a + 4 && i <= last; ++i) {
    double w = 1.0;
    for (Eigen::Index j = a; j < a + 4 && j <= last; ++j) {
      if (j != i) w *= (u - t[j]) / (t[i] - t[j]);
    }
    v += w * x[i];
  }
  return v;
}

}  // namespace

std::vector<std::pair<Eigen::Index, Eigen::Index>> LogSegments(const IdentificationLog& log,
                                                               double max_gap) {
  const Eigen::Index N = log.time.size();
  std::vector<double> h(N - 1);
  for (Eigen::Index k = 0; k + 1 < N; ++k) h[k] = log.time[k + 1] - log.time[k];
  const double gap = max_gap * Median(h);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> out;
  Eigen::Index start = 0;
  for (Eigen::Index k = 0; k < N; ++k) {
    const bool last = k + 1 == N || log.brake.row(k + 1) != log.brake.row(start) || h[k] > gap;
    if (last) {
      out.push_back({start, k});
      start = k + 1;
    }
  }
  return out;
}

std::vector<RegressionSample> BuildRegressionSamples(const Model& model,
                                                     const std::vector<IdentificationLog>& logs,
                                                     const FilterOptions& options,
                                                     const SignalCorrections& corrections) {
  std::vector<RegressionSample> out;
  const int n = model.dof();
  Require(corrections.encoder_offset.size() == 0 || corrections.encoder_offset.size() == n,
          "encoder_offset", "one offset per joint (" + std::to_string(n) + ")",
          corrections.encoder_offset.size());
  Require(std::isfinite(corrections.delay), "delay", "a finite delay in s", corrections.delay);
  Require(std::isfinite(options.max_gap) && options.max_gap > 1.0, "max_gap",
          "a factor > 1 of the median sample interval", options.max_gap);
  for (size_t li = 0; li < logs.size(); ++li) {
    const IdentificationLog& log = logs[li];
    log.Validate(n);
    std::vector<double> h(log.time.size() - 1);
    for (size_t k = 0; k < h.size(); ++k) h[k] = log.time[k + 1] - log.time[k];
    const double T_log = Median(h);
    options.Validate(T_log);
    std::vector<HeldIntegral> torque;
    Eigen::MatrixXd q = log.q;
    for (int i = 0; i < n; ++i) {
      if (corrections.encoder_offset.size()) q.col(i).array() -= corrections.encoder_offset[i];
    }
    std::vector<Eigen::VectorXd> tau_cols(n);
    for (int i = 0; i < n; ++i) tau_cols[i] = log.tau.col(i);
    for (int i = 0; i < n; ++i) torque.emplace_back(log.time, tau_cols[i]);
    int kept = 0;
    for (const auto& [first, last] : LogSegments(log, options.max_gap)) {
      const Eigen::Index count = last - first + 1;
      if (count < 8) continue;
      // Uniform grid: the samples themselves if the piece is periodic, else its median interval.
      std::vector<double> hs(h.begin() + first, h.begin() + last);
      const double T = Median(hs);
      bool uniform = true;
      for (double v : hs) uniform = uniform && std::abs(v - T) <= 1e-9 * T;
      const double span = log.time[last] - log.time[first];
      const Eigen::Index len =
          uniform ? count : static_cast<Eigen::Index>(std::floor(span / T + 1e-9)) + 1;
      const int edge = options.edge >= 0
                           ? options.edge
                           : static_cast<int>(std::ceil(10.0 / (2 * M_PI * options.cutoff * T)));
      if (len <= 2 * edge + 4) continue;
      Eigen::VectorXd u(len);
      for (Eigen::Index j = 0; j < len; ++j)
        u[j] = uniform ? log.time[first + j] : log.time[first] + static_cast<double>(j) * T;
      JointMask locked = 0;
      for (int i = 0; i < n; ++i) {
        if (log.brake(first, i) && !model.is_active(i)) locked |= JointMask{1} << i;
      }
      Eigen::MatrixXd qf(len, n), tf(len, n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd qi(len), ti(len);
        const Eigen::VectorXd col = q.col(i);
        Eigen::Index hint = first, ghint = first;
        for (Eigen::Index j = 0; j < len; ++j) {
          qi[j] = uniform ? col[first + j] : Interpolate(log.time, col, first, last, u[j], hint);
        }
        // τ̄_j from the second difference of G, for j = 1 .. len-3; the ends repeat (dropped).
        const double inv = 1.0 / (2.0 * T * T);
        for (Eigen::Index j = 1; j + 2 < len; ++j) {
          const double d = corrections.delay;
          Eigen::Index g = ghint;
          const long double a = torque[i](u[j - 1] - d, g);
          ghint = g;
          const long double b = torque[i](u[j] - d, g);
          const long double c = torque[i](u[j + 1] - d, g);
          const long double e = torque[i](u[j + 2] - d, g);
          ti[j] = static_cast<double>((e - c - b + a) * inv);
        }
        ti[0] = ti[1];
        ti[len - 2] = ti[len - 1] = ti[len - 3];
        qf.col(i) = ZeroPhaseLowPass(qi, options.cutoff, T);
        tf.col(i) = ZeroPhaseLowPass(ti, options.cutoff, T);
      }
      // Velocity reversals: sign changes of the interval velocity, per joint.
      const int guard = options.reversal_guard >= 0
                            ? options.reversal_guard
                            : static_cast<int>(std::ceil(6.0 / (2 * M_PI * options.cutoff * T)));
      std::vector<std::vector<Eigen::Index>> reversals(n);
      for (int i = 0; i < n; ++i) {
        for (Eigen::Index k = 1; k + 1 < len; ++k) {
          const double a = qf(k, i) - qf(k - 1, i), b = qf(k + 1, i) - qf(k, i);
          if ((a > 0 && b <= 0) || (a < 0 && b >= 0)) reversals[i].push_back(k);
        }
      }
      std::vector<size_t> next(n, 0);
      for (Eigen::Index k = std::max<Eigen::Index>(edge, 1); k + 2 < len - edge; ++k) {
        JointMask near = 0;
        for (int i = 0; i < n; ++i) {
          auto& r = reversals[i];
          while (next[i] < r.size() && r[next[i]] < k - guard) ++next[i];
          if (next[i] < r.size() && r[next[i]] <= k + guard) near |= JointMask{1} << i;
        }
        if ((kept++) % options.decimate != 0) continue;
        RegressionSample s;
        s.q.resize(n);
        s.qd.resize(n);
        s.qdd.resize(n);
        s.tau.resize(n);
        for (int i = 0; i < n; ++i) {
          const bool lock = (locked >> i) & 1u;
          s.q[i] = 0.5 * (qf(k, i) + qf(k + 1, i));
          s.qd[i] = lock ? 0.0 : (qf(k + 1, i) - qf(k, i)) / T;
          s.qdd[i] =
              lock ? 0.0 : (qf(k + 2, i) - qf(k + 1, i) - qf(k, i) + qf(k - 1, i)) / (2 * T * T);
          s.tau[i] = tf(k, i);
        }
        s.locked = locked;
        s.near_reversal = near & ~locked;
        s.log = static_cast<int>(li);
        s.time = u[k] + 0.5 * T;
        out.push_back(s);
      }
    }
  }
  return out;
}

}  // namespace passivearm::identification
