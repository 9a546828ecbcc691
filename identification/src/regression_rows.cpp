#include "passivearm/identification/regression_rows.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "passivearm/model/error.hpp"
#include "passivearm/model/regressor.hpp"

namespace passivearm::identification {

const char* ToString(RowMethod method) {
  return method == RowMethod::kParallel ? "parallel" : "prefilter";
}

void FilterOptions::Validate(double sample_time) const {
  // Below 1 µs (a recording at over 1 MHz) the filters' lengths in samples no longer fit.
  Require(std::isfinite(sample_time) && sample_time >= 1e-6, "sample interval",
          "a median sample interval of at least 1e-6 s", sample_time);
  Require(std::isfinite(cutoff) && cutoff > 0.0 && cutoff < 0.5 / sample_time, "cutoff",
          "a frequency in (0, " + NumberText(0.5 / sample_time, 6) + ") Hz", cutoff);
  Require(position_cutoff == -1.0 || position_cutoff == 0.0 ||
              (std::isfinite(position_cutoff) && position_cutoff >= cutoff &&
               position_cutoff < 0.5 / sample_time),
          "position_cutoff",
          "0 (none), -1 (4 x cutoff) or a frequency in [cutoff, " +
              NumberText(0.5 / sample_time, 6) + ") Hz",
          position_cutoff);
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
  // In double first: for a short interval the padding would overflow an index.
  const Eigen::Index pad = static_cast<Eigen::Index>(
      std::min(static_cast<double>(N - 1), std::ceil(3.0 / (2 * M_PI * cutoff * T)) * 3));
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
  std::vector<std::pair<Eigen::Index, Eigen::Index>> out;
  Eigen::Index start = 0;
  double gap = 0.0;
  auto segment_gap = [&](Eigen::Index first) {
    Eigen::Index last = first;
    while (last + 1 < N && log.SegmentOf(last + 1) == log.SegmentOf(first)) ++last;
    std::vector<double> h;
    for (Eigen::Index k = first; k < last; ++k) h.push_back(log.time[k + 1] - log.time[k]);
    return h.empty() ? INFINITY : max_gap * Median(h);
  };
  gap = segment_gap(0);
  for (Eigen::Index k = 0; k < N; ++k) {
    const bool new_segment = k + 1 < N && log.SegmentOf(k + 1) != log.SegmentOf(k);
    const bool last = k + 1 == N || new_segment || log.brake.row(k + 1) != log.brake.row(start) ||
                      log.time[k + 1] - log.time[k] > gap;
    if (last) {
      out.push_back({start, k});
      start = k + 1;
      if (new_segment) gap = segment_gap(k + 1);
    }
  }
  return out;
}

namespace {

// The median sample interval over the intervals inside recording segments.
double MedianInterval(const IdentificationLog& log) {
  std::vector<double> h;
  for (Eigen::Index k = 0; k + 1 < log.time.size(); ++k) {
    if (log.SegmentOf(k + 1) == log.SegmentOf(k)) h.push_back(log.time[k + 1] - log.time[k]);
  }
  return h.empty() ? NAN : Median(h);
}

// Linear interpolation of a sampled signal at u (held at the ends), within [first, last].
double InterpolateLinear(const Eigen::VectorXd& t, const Eigen::VectorXd& x, Eigen::Index first,
                         Eigen::Index last, double u, Eigen::Index& hint) {
  if (u <= t[first]) return x[first];
  if (u >= t[last]) return x[last];
  while (hint + 1 < last && t[hint + 1] <= u) ++hint;
  while (hint > first && t[hint] > u) --hint;
  const double w = (u - t[hint]) / (t[hint + 1] - t[hint]);
  return (1.0 - w) * x[hint] + w * x[hint + 1];
}

// factor / (2π f T) samples, rounded up; at most 1e8 (a piece that short is skipped anyway).
int DefaultSamples(double factor, double cutoff, double T) {
  const double samples = std::ceil(factor / (2 * M_PI * cutoff * T));
  return samples < 1e8 ? static_cast<int>(samples) : 100000000;
}

}  // namespace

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
  const bool parallel = options.method == RowMethod::kParallel;
  int piece = 0;
  for (size_t li = 0; li < logs.size(); ++li) {
    const IdentificationLog& log = logs[li];
    log.Validate(n);
    options.Validate(MedianInterval(log));
    const bool held = log.timing == TorqueTiming::kHeld;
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
      std::vector<double> hs;
      for (Eigen::Index k = first; k < last; ++k) hs.push_back(log.time[k + 1] - log.time[k]);
      const double T = Median(hs);
      bool uniform = true;
      for (double v : hs) uniform = uniform && std::abs(v - T) <= 1e-9 * T;
      const double span = log.time[last] - log.time[first];
      const Eigen::Index len =
          uniform ? count : static_cast<Eigen::Index>(std::floor(span / T + 1e-9)) + 1;
      // kPrefilter drops the filter's edges here; kParallel after filtering the rows.
      const int edge = parallel            ? 0
                       : options.edge >= 0 ? options.edge
                                           : DefaultSamples(10.0, options.cutoff, T);
      if (len <= 2 * edge + 4) continue;
      Eigen::VectorXd u(len);
      for (Eigen::Index j = 0; j < len; ++j)
        u[j] = uniform ? log.time[first + j] : log.time[first] + static_cast<double>(j) * T;
      JointMask locked = 0;
      for (int i = 0; i < n; ++i) {
        if (log.brake(first, i) && !model.is_active(i)) locked |= JointMask{1} << i;
      }
      double position_cutoff = options.cutoff;
      if (parallel) {
        position_cutoff = options.position_cutoff;
        if (position_cutoff < 0.0) {
          position_cutoff = 4.0 * options.cutoff;
          if (position_cutoff >= 0.4 / T) position_cutoff = 0.0;
        }
      }
      Eigen::MatrixXd qf(len, n), tf(len, n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd qi(len), ti(len);
        const Eigen::VectorXd col = q.col(i);
        Eigen::Index hint = first, ghint = first, thint = first;
        for (Eigen::Index j = 0; j < len; ++j) {
          qi[j] = uniform ? col[first + j] : Interpolate(log.time, col, first, last, u[j], hint);
        }
        const double d = corrections.delay;
        if (held) {
          // τ̄_j from the second difference of G, for j = 1 .. len-3; the ends repeat (unused).
          const double inv = 1.0 / (2.0 * T * T);
          for (Eigen::Index j = 1; j + 2 < len; ++j) {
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
        } else {
          for (Eigen::Index j = 0; j < len; ++j) {
            ti[j] = uniform && d == 0.0
                        ? tau_cols[i][first + j]
                        : InterpolateLinear(log.time, tau_cols[i], first, last, u[j] - d, thint);
          }
        }
        qf.col(i) = position_cutoff > 0.0 ? ZeroPhaseLowPass(qi, position_cutoff, T) : qi;
        tf.col(i) = parallel ? ti : ZeroPhaseLowPass(ti, options.cutoff, T);
      }
      // Velocity reversals: sign changes of the interval velocity, per joint.
      const int guard = options.reversal_guard >= 0 ? options.reversal_guard
                                                    : DefaultSamples(6.0, options.cutoff, T);
      std::vector<std::vector<Eigen::Index>> reversals(n);
      for (int i = 0; guard > 0 && i < n; ++i) {
        for (Eigen::Index k = 1; k + 1 < len; ++k) {
          const double a = qf(k, i) - qf(k - 1, i), b = qf(k + 1, i) - qf(k, i);
          if ((a > 0 && b <= 0) || (a < 0 && b >= 0)) reversals[i].push_back(k);
        }
      }
      std::vector<size_t> next(n, 0);
      // Held: state at k+½ needs k-1..k+2; sampled: state at k needs k-1..k+1.
      const Eigen::Index stop = held ? len - 2 : len - 1;
      for (Eigen::Index k = std::max<Eigen::Index>(edge, 1); k < stop - edge; ++k) {
        JointMask near = 0;
        for (int i = 0; guard > 0 && i < n; ++i) {
          auto& r = reversals[i];
          while (next[i] < r.size() && r[next[i]] < k - guard) ++next[i];
          if (next[i] < r.size() && r[next[i]] <= k + guard) near |= JointMask{1} << i;
        }
        if (!parallel && (kept++) % options.decimate != 0) continue;
        RegressionSample s;
        s.q.resize(n);
        s.qd.resize(n);
        s.qdd.resize(n);
        s.tau.resize(n);
        for (int i = 0; i < n; ++i) {
          const bool lock = (locked >> i) & 1u;
          if (held) {
            s.q[i] = 0.5 * (qf(k, i) + qf(k + 1, i));
            s.qd[i] = lock ? 0.0 : (qf(k + 1, i) - qf(k, i)) / T;
            s.qdd[i] =
                lock ? 0.0 : (qf(k + 2, i) - qf(k + 1, i) - qf(k, i) + qf(k - 1, i)) / (2 * T * T);
          } else {
            s.q[i] = qf(k, i);
            s.qd[i] = lock ? 0.0 : (qf(k + 1, i) - qf(k - 1, i)) / (2 * T);
            s.qdd[i] = lock ? 0.0 : (qf(k + 1, i) - 2 * qf(k, i) + qf(k - 1, i)) / (T * T);
          }
          s.tau[i] = tf(k, i);
        }
        s.locked = locked;
        s.near_reversal = near & ~locked;
        s.log = static_cast<int>(li);
        s.piece = piece;
        s.time = u[k] + (held ? 0.5 * T : 0.0);
        out.push_back(s);
      }
      ++piece;
    }
  }
  return out;
}

RegressionRows BuildRegressionRows(const Model& given, const Parametrization& set,
                                   const std::vector<IdentificationLog>& logs,
                                   const FilterOptions& options,
                                   const SignalCorrections& corrections, bool passive_rows) {
  const Model model = corrections.coulomb_smoothing_velocity > 0.0
                          ? given.WithCoulombSmoothing(corrections.coulomb_smoothing_velocity)
                          : given;
  const int n = model.dof(), p = set.size();
  Require(set.to_standard.rows() == model.num_params(), "parametrisation",
          std::to_string(model.num_params()) + " standard rows", set.to_standard.rows());
  const std::vector<RegressionSample> samples =
      BuildRegressionSamples(model, logs, options, corrections);
  // Joints with Coulomb friction (fitted or fixed non-zero) are subject to the reversal guard.
  JointMask coulomb = 0;
  for (int i = 0; i < n; ++i) {
    const int c = StandardIndex(i, StandardParam::kCoulomb);
    if (set.offset[c] != 0.0 || set.to_standard.row(c).cwiseAbs().maxCoeff() > 0.0)
      coulomb |= JointMask{1} << i;
  }
  auto row_of = [&](const RegressionSample& s, int i) {
    return model.is_active(i) || (!((s.locked >> i) & 1u) && passive_rows);
  };
  RegressionRows out;
  out.samples = static_cast<int>(samples.size());
  // Raw rows, grouped by (piece, joint) so that each group is one time series to filter.
  struct Series {
    int piece, joint;
    std::vector<Eigen::Index> rows;  // indices into the raw arrays
  };
  std::vector<Series> series;
  std::vector<Eigen::RowVectorXd> raw_rows;
  std::vector<double> raw_b;
  std::vector<char> keep;
  std::vector<const RegressionSample*> origin;
  std::vector<int> joint_of;
  std::map<std::pair<int, int>, size_t> series_of;
  RegressorMatrix Y;
  Eigen::MatrixXd Yt;
  Eigen::VectorXd known;
  for (const RegressionSample& s : samples) {
    Regressor(model, s.q, s.qd, s.qdd, Y);
    Yt.noalias() = Eigen::MatrixXd(Y) * set.to_standard;
    known.noalias() = Eigen::MatrixXd(Y) * set.offset;
    for (int i = 0; i < n; ++i) {
      if (!row_of(s, i)) continue;
      const auto [it, fresh] = series_of.try_emplace({s.piece, i}, series.size());
      if (fresh) series.push_back({s.piece, i, {}});
      series[it->second].rows.push_back(static_cast<Eigen::Index>(raw_b.size()));
      joint_of.push_back(i);
      raw_rows.push_back(Yt.row(i));
      raw_b.push_back((model.is_active(i) ? s.tau[i] : 0.0) - known[i]);
      keep.push_back(!(((s.near_reversal & coulomb) >> i) & 1u));
      origin.push_back(&s);
    }
  }
  const Eigen::Index R = static_cast<Eigen::Index>(raw_b.size());
  Eigen::MatrixXd fA(R, p), rA(R, p);
  Eigen::VectorXd fb(R), rb(R);
  for (Eigen::Index r = 0; r < R; ++r) {
    rA.row(r) = raw_rows[r];
    rb[r] = raw_b[r];
  }
  fA = rA;
  fb = rb;
  std::vector<char> use(keep.begin(), keep.end());
  if (options.method == RowMethod::kParallel) {
    for (const Series& sr : series) {
      const Eigen::Index m = static_cast<Eigen::Index>(sr.rows.size());
      const double T =
          m > 1 ? (origin[sr.rows[m - 1]]->time - origin[sr.rows[0]]->time) / (m - 1) : 0.0;
      const int edge =
          options.edge >= 0 ? options.edge : (T > 0 ? DefaultSamples(10.0, options.cutoff, T) : 0);
      if (m <= 2 * edge + 4) {
        for (Eigen::Index r : sr.rows) use[r] = 0;
        continue;
      }
      Eigen::VectorXd x(m);
      for (int c = 0; c <= p; ++c) {
        for (Eigen::Index j = 0; j < m; ++j) x[j] = c < p ? rA(sr.rows[j], c) : rb[sr.rows[j]];
        const Eigen::VectorXd y = ZeroPhaseLowPass(x, options.cutoff, T);
        for (Eigen::Index j = 0; j < m; ++j) (c < p ? fA(sr.rows[j], c) : fb[sr.rows[j]]) = y[j];
      }
      for (Eigen::Index j = 0; j < m; ++j) {
        const bool inside = j >= edge && j < m - edge && (j - edge) % options.decimate == 0;
        if (!inside) use[sr.rows[j]] = 0;
      }
    }
  }
  Eigen::Index count = 0;
  for (Eigen::Index r = 0; r < R; ++r) {
    count += use[r] != 0;
    // Only rows the guard alone removes count as rejected.
    if (!keep[r]) ++out.rejected;
  }
  out.A.resize(count, p);
  out.raw_A.resize(count, p);
  out.b.resize(count);
  out.raw_b.resize(count);
  out.kind.reserve(count);
  Eigen::Index w = 0;
  // Rows in sample order (joints interleaved), as the samples came.
  for (Eigen::Index r = 0; r < R; ++r) {
    if (!use[r]) continue;
    out.A.row(w) = fA.row(r);
    out.raw_A.row(w) = rA.row(r);
    out.b[w] = fb[r];
    out.raw_b[w] = rb[r];
    ++w;
  }
  for (Eigen::Index r = 0; r < R; ++r) {
    if (!use[r]) continue;
    const RegressionSample& s = *origin[r];
    const int i = joint_of[r];
    out.kind.push_back(model.is_active(i) ? i : n + i);
    out.log.push_back(s.log);
    out.piece.push_back(s.piece);
    out.time.push_back(s.time);
  }
  return out;
}

}  // namespace passivearm::identification
