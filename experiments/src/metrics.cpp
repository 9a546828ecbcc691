#include "passivearm/experiments/metrics.hpp"

#include <algorithm>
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
            n = static_cast<int>(rec.state_q.cols());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The coordinate each reference column drives at sample s (a switch of coordinate changes it).
  auto col = [&](int s, int k) {
    return s < rec.ref_coordinate.rows() && rec.ref_coordinate(s, k) >= 0 ? rec.ref_coordinate(s, k)
                                                                          : controlled[k];
  };
  // The coordinates controlled at the end, and the others of the run's set in their order.
  std::vector<int> final_controlled(controlled.begin(), controlled.end()), final_compensating;
  for (int k = 0; k < r && N > 0; ++k) final_controlled[k] = col(N - 1, k);
  std::vector<int> all(controlled.begin(), controlled.end());
  all.insert(all.end(), compensating.begin(), compensating.end());
  std::sort(all.begin(), all.end());
  for (int j : all) {
    if (std::find(final_controlled.begin(), final_controlled.end(), j) == final_controlled.end())
      final_compensating.push_back(j);
  }
  const int c = static_cast<int>(final_compensating.size());
  for (int k = 0; k < r; ++k) m.controlled.push_back(rec.coordinate_names[final_controlled[k]]);
  for (int j : final_compensating) m.compensating.push_back(rec.coordinate_names[j]);
  for (int i = 0; i < n; ++i) m.joints.push_back("q" + std::to_string(i + 1));
  m.steady_state_error_measured.setConstant(r, nan);
  m.steady_state_error_true.setConstant(r, nan);
  m.rms_tracking_error.setConstant(r, nan);
  m.settling_time.setConstant(r, nan);
  m.overshoot.setConstant(r, nan);
  m.max_abs_torque.setConstant(n, nan);
  m.max_abs_torque_applied.setConstant(n, nan);
  m.drift_velocity.setConstant(c, nan);
  if (N == 0) return m;
  // First sample of the final window ending at sample `last`, not before `from`.
  auto window_start = [&](int from, int last) {
    int first = last;
    while (first > from && rec.time[first - 1] >= rec.time[last] - final_window - 1e-12) --first;
    return first;
  };
  const int first = window_start(0, N - 1);
  const int window = N - first;
  auto error = [&](int s, int k) { return rec.ref_p(s, k) - rec.p(s, col(s, k)); };
  // Phases: maximal runs of samples with the same controlled coordinates.
  auto same = [&](int a, int b) {
    for (int k = 0; k < r; ++k) {
      if (col(a, k) != col(b, k)) return false;
    }
    return true;
  };
  int last_phase = 0;  // first sample of the last phase
  for (int a = 0; a < N;) {
    last_phase = a;
    int b = a;
    while (b + 1 < N && same(b + 1, a)) ++b;
    PhaseMetrics ph;
    ph.start = rec.time[a];
    ph.end = rec.time[b];
    ph.rms_error.setZero(r);
    ph.final_error.setZero(r);
    const int f = window_start(a, b);
    for (int k = 0; k < r; ++k) {
      ph.controlled.push_back(rec.coordinate_names[col(a, k)]);
      for (int s = a; s <= b; ++s) ph.rms_error[k] += error(s, k) * error(s, k);
      for (int s = f; s <= b; ++s) ph.final_error[k] += std::abs(error(s, k));
      ph.rms_error[k] = std::sqrt(ph.rms_error[k] / (b - a + 1));
      ph.final_error[k] /= (b - f + 1);
    }
    m.phases.push_back(ph);
    a = b + 1;
  }
  for (int k = 0; k < r; ++k) {
    double sm = 0.0, st = 0.0, sq = 0.0;
    for (int s = first; s < N; ++s) {
      sm += std::abs(rec.ref_p(s, k) - rec.measured_p(s, col(s, k)));
      st += std::abs(error(s, k));
    }
    for (int s = 0; s < N; ++s) sq += error(s, k) * error(s, k);
    m.steady_state_error_measured[k] = sm / window;
    m.steady_state_error_true[k] = st / window;
    m.rms_tracking_error[k] = std::sqrt(sq / N);
    int last_out = -1;
    for (int s = 0; s < N; ++s) {
      if (!(std::abs(error(s, k)) <= band)) last_out = s;
    }
    if (last_out < N - 1) m.settling_time[k] = last_out < 0 ? 0.0 : rec.time[last_out + 1];
    const int j = final_controlled[k];
    const double goal = rec.ref_p(N - 1, k), step = goal - rec.p(last_phase, j);
    if (std::abs(step) > band) {
      double past = 0.0;
      for (int s = last_phase; s < N; ++s)
        past = std::max(past, (step > 0 ? 1.0 : -1.0) * (rec.p(s, j) - goal));
      m.overshoot[k] = past;
    }
  }
  for (int i = 0; i < n; ++i) {
    m.max_abs_torque[i] = rec.tau.col(i).cwiseAbs().maxCoeff();
    if (rec.tau_applied.rows() == N)
      m.max_abs_torque_applied[i] = rec.tau_applied.col(i).cwiseAbs().maxCoeff();
  }
  for (int k = 0; k < c; ++k) {
    if (window < 2) break;
    const int j = final_compensating[k];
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
  if (m.phases.size() > 1) {
    for (const PhaseMetrics& ph : m.phases) {
      std::string names, errors;
      for (size_t k = 0; k < ph.controlled.size(); ++k) {
        names += (k ? "," : "") + ph.controlled[k];
        std::snprintf(buf, sizeof(buf), "%s%.3g %s", k ? ", " : "", ph.final_error[k],
                      CoordinateUnit(ph.controlled[k]).c_str());
        errors += buf;
      }
      std::snprintf(buf, sizeof(buf), "  phase %.3f-%.3f s: %s controlled, error at its end %s\n",
                    ph.start, ph.end, names.c_str(), errors.c_str());
      out += buf;
    }
  }
  for (size_t k = 0; k < m.controlled.size(); ++k) {
    const std::string unit = CoordinateUnit(m.controlled[k]);
    std::snprintf(buf, sizeof(buf),
                  "  %-6s steady-state error %.3g %s (measured) / %.3g %s (true), rms %.3g %s, "
                  "settled at %.3g s",
                  m.controlled[k].c_str(), m.steady_state_error_measured[k], unit.c_str(),
                  m.steady_state_error_true[k], unit.c_str(), m.rms_tracking_error[k], unit.c_str(),
                  m.settling_time[k]);
    out += buf;
    if (k < static_cast<size_t>(m.overshoot.size()) && !std::isnan(m.overshoot[k])) {
      std::snprintf(buf, sizeof(buf), ", overshoot %.3g %s", m.overshoot[k], unit.c_str());
      out += buf;
    }
    out += "\n";
  }
  for (size_t k = 0; k < m.compensating.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "  %-6s drift %.3g %s over the final %.3g s\n",
                  m.compensating[k].c_str(), m.drift_velocity[k],
                  CoordinateUnit(m.compensating[k], true).c_str(), m.final_window);
    out += buf;
  }
  std::string torques;
  for (size_t i = 0; i < m.joints.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%s %.4g", i ? ", " : "", m.joints[i].c_str(),
                  m.max_abs_torque[i]);
    torques += buf;
    // The applied torque where it differs in the digits shown (a limit, the DAC, noise).
    if (i < static_cast<size_t>(m.max_abs_torque_applied.size()) &&
        !std::isnan(m.max_abs_torque_applied[i])) {
      char applied[64];
      std::snprintf(applied, sizeof(applied), " %.4g", m.max_abs_torque_applied[i]);
      if (std::string(buf).find(applied) == std::string::npos) {
        torques += std::string(" (applied") + applied + ")";
      }
    }
  }
  out += "  max |tau| commanded (N m): " + torques + "\n";
  if (!std::isnan(m.adaptation_final_error)) {
    std::snprintf(buf, sizeof(buf),
                  "  adaptation: largest error at the end %.3g%%, within 5%% from %.3g s\n",
                  100 * m.adaptation_final_error, m.adaptation_time_to_5_percent);
    out += buf;
  }
  return out;
}

SampleStatistics MeanAndSd(const std::vector<double>& values) {
  SampleStatistics out;
  const double n = static_cast<double>(values.size());
  if (values.empty()) return out;
  double sum = 0.0, low = values[0], high = values[0];
  for (double v : values) {
    sum += v;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  if (std::isnan(sum)) return {sum, sum};  // a NaN among them (min and max would skip it)
  if (low == high) {  // all equal: that value and no spread, whatever the rounding of the sum
    out.mean = low;
    return out;
  }
  out.mean = sum / n;
  // Σd² less (Σd)²/n takes out the error the rounded mean leaves in every deviation d.
  double sum_d = 0.0, sum_d2 = 0.0;
  for (double v : values) {
    const double d = v - out.mean;
    sum_d += d;
    sum_d2 += d * d;
  }
  out.sd = std::sqrt(std::max(0.0, (sum_d2 - sum_d * sum_d / n) / (n - 1.0)));
  return out;
}

}  // namespace passivearm::experiments
