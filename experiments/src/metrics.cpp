#include "passivearm/experiments/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace passivearm::experiments {

Metrics ComputeMetrics(const Recording& rec, const IndexList& controlled,
                       const IndexList& compensating, double final_window, double band,
                       const AdaptationTruth& adaptation) {
  Metrics m;
  m.final_window = final_window;
  m.settling_band = band;
  const int N = rec.size, r = static_cast<int>(controlled.size()),
            c = static_cast<int>(compensating.size()), n = static_cast<int>(rec.state_q.cols());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < r; ++k) m.controlled.push_back(rec.coordinate_names[controlled[k]]);
  for (int k = 0; k < c; ++k) m.compensating.push_back(rec.coordinate_names[compensating[k]]);
  for (int i = 0; i < n; ++i) m.joints.push_back("q" + std::to_string(i + 1));
  m.steady_state_error_measured.setConstant(r, nan);
  m.steady_state_error_true.setConstant(r, nan);
  m.rms_tracking_error.setConstant(r, nan);
  m.settling_time.setConstant(r, nan);
  m.max_abs_torque.setConstant(n, nan);
  m.drift_velocity.setConstant(c, nan);
  if (N == 0) return m;
  const double t_end = rec.time[N - 1];
  int first = N - 1;
  while (first > 0 && rec.time[first - 1] >= t_end - final_window - 1e-12) --first;
  const int window = N - first;
  for (int k = 0; k < r; ++k) {
    // The coordinate each reference column refers to may change (a switch of coordinate).
    auto col = [&](int s) {
      return rec.ref_coordinate(s, k) >= 0 ? rec.ref_coordinate(s, k) : controlled[k];
    };
    double sm = 0.0, st = 0.0, sq = 0.0;
    for (int s = first; s < N; ++s) {
      sm += std::abs(rec.ref_p(s, k) - rec.measured_p(s, col(s)));
      st += std::abs(rec.ref_p(s, k) - rec.p(s, col(s)));
    }
    for (int s = 0; s < N; ++s) sq += std::pow(rec.ref_p(s, k) - rec.p(s, col(s)), 2);
    m.steady_state_error_measured[k] = sm / window;
    m.steady_state_error_true[k] = st / window;
    m.rms_tracking_error[k] = std::sqrt(sq / N);
    int last_out = -1;
    for (int s = 0; s < N; ++s) {
      if (!(std::abs(rec.ref_p(s, k) - rec.p(s, col(s))) <= band)) last_out = s;
    }
    if (last_out < N - 1) m.settling_time[k] = last_out < 0 ? 0.0 : rec.time[last_out + 1];
  }
  for (int i = 0; i < n; ++i) m.max_abs_torque[i] = rec.tau.col(i).cwiseAbs().maxCoeff();
  for (int k = 0; k < c; ++k) {
    if (window < 2) break;
    const int j = compensating[k];
    double st = 0, sv = 0, stt = 0, stv = 0;
    for (int s = first; s < N; ++s) {
      const double t = rec.time[s], v = rec.p(s, j);
      st += t, sv += v, stt += t * t, stv += t * v;
    }
    const double denom = window * stt - st * st;
    m.drift_velocity[k] = denom > 0 ? (window * stv - st * sv) / denom : nan;
  }
  const RecordedSeries* estimate = rec.FindSeries(kAdaptationEstimate);
  const Eigen::Index p = adaptation.values.size();
  if (p > 0 && estimate && estimate->values.rows() == N && estimate->values.cols() == p && N > 0) {
    auto error = [&](int s) {
      double e = 0.0;
      for (Eigen::Index i = 0; i < p; ++i) {
        const double truth = adaptation.values[i];
        const double d = std::abs(estimate->values(s, i) - truth);
        e = std::max(e, truth != 0.0 ? d / std::abs(truth) : d);
      }
      return e;
    };
    m.adaptation_final_error = error(N - 1);
    int last_out = -1;
    for (int s = 0; s < N; ++s) {
      if (rec.time[s] < adaptation.from || !(error(s) <= 0.05)) last_out = s;
    }
    if (last_out < N - 1) m.adaptation_time_to_5_percent = rec.time[last_out + 1];
  }
  return m;
}

std::string CoordinateUnit(const std::string& name, bool rate, bool accel) {
  const std::string base = (name == "x" || name == "y") ? "m" : "rad";
  if (accel) return base + "/s^2";
  if (rate) return base + "/s";
  return base;
}

std::string FormatMetrics(const Metrics& m) {
  std::string out;
  char buf[320];
  for (size_t k = 0; k < m.controlled.size(); ++k) {
    const std::string unit = CoordinateUnit(m.controlled[k]);
    std::snprintf(buf, sizeof(buf),
                  "  %-6s steady-state error %.3g %s (measured) / %.3g %s (true), rms %.3g %s, "
                  "settled at %.3g s\n",
                  m.controlled[k].c_str(), m.steady_state_error_measured[k], unit.c_str(),
                  m.steady_state_error_true[k], unit.c_str(), m.rms_tracking_error[k], unit.c_str(),
                  m.settling_time[k]);
    out += buf;
  }
  for (size_t k = 0; k < m.compensating.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "  %-6s drift %.3g %s over the final %.3g s\n",
                  m.compensating[k].c_str(), m.drift_velocity[k],
                  CoordinateUnit(m.compensating[k], true).c_str(), m.final_window);
    out += buf;
  }
  std::string torques;
  for (size_t i = 0; i < m.joints.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%s %.3g", i ? ", " : "", m.joints[i].c_str(),
                  m.max_abs_torque[i]);
    torques += buf;
  }
  out += "  max |tau| (N m): " + torques + "\n";
  if (!std::isnan(m.adaptation_final_error)) {
    std::snprintf(buf, sizeof(buf),
                  "  adaptation: largest error at the end %.3g%%, within 5%% from %.3g s\n",
                  100 * m.adaptation_final_error, m.adaptation_time_to_5_percent);
    out += buf;
  }
  return out;
}

}  // namespace passivearm::experiments
