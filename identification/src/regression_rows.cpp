#include "passivearm/identification/regression_rows.hpp"

#include <cmath>

#include "passivearm/error.hpp"

namespace passivearm::identification {

void FilterOptions::Validate(double sample_time) const {
  Require(std::isfinite(cutoff) && cutoff > 0.0 && cutoff < 0.5 / sample_time, "cutoff",
          "a frequency in (0, " + std::to_string(0.5 / sample_time) + ") Hz", cutoff);
  Require(edge >= -1, "edge", "a sample count >= 0 (or -1 for the default)", edge);
  Require(decimate >= 1, "decimate", "a factor >= 1", decimate);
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

std::vector<RegressionSample> BuildRegressionSamples(const Model& model,
                                                     const std::vector<IdentificationLog>& logs,
                                                     const FilterOptions& options) {
  std::vector<RegressionSample> out;
  const int n = model.dof();
  for (size_t li = 0; li < logs.size(); ++li) {
    const IdentificationLog& log = logs[li];
    log.Validate(n);
    const Eigen::Index N = log.time.size();
    const double T = (log.time[N - 1] - log.time[0]) / static_cast<double>(N - 1);
    options.Validate(T);
    const int edge = options.edge >= 0
                         ? options.edge
                         : static_cast<int>(std::ceil(10.0 / (2 * M_PI * options.cutoff * T)));
    // Segments of constant brake state.
    Eigen::Index start = 0;
    int kept = 0;
    while (start < N) {
      Eigen::Index end = start;
      while (end + 1 < N && log.brake.row(end + 1) == log.brake.row(start)) ++end;
      const Eigen::Index len = end - start + 1;
      if (len > 2 * edge + 4) {
        JointMask locked = 0;
        for (int i = 0; i < n; ++i) {
          if (log.brake(start, i) && !model.is_active(i)) locked |= JointMask{1} << i;
        }
        Eigen::MatrixXd qf(len, n), tf(len, n);
        for (int i = 0; i < n; ++i) {
          qf.col(i) = ZeroPhaseLowPass(log.q.col(i).segment(start, len), options.cutoff, T);
          tf.col(i) = ZeroPhaseLowPass(log.tau.col(i).segment(start, len), options.cutoff, T);
        }
        for (Eigen::Index k = std::max<Eigen::Index>(edge, 1); k + 2 < len - edge; ++k) {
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
            // With held torques the acceleration is piecewise constant, and the difference
            // quotient above averages those of intervals k-1, k, k+1 with weights 1/4, 1/2,
            // 1/4: pair it with the same average of the torque.
            s.tau[i] = 0.25 * tf(k - 1, i) + 0.5 * tf(k, i) + 0.25 * tf(k + 1, i);
          }
          s.locked = locked;
          s.log = static_cast<int>(li);
          s.time = log.time[start + k] + 0.5 * T;
          out.push_back(s);
        }
      }
      start = end + 1;
    }
  }
  return out;
}

}  // namespace passivearm::identification
