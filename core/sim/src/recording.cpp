#include "passivearm/sim/recording.hpp"

#include <limits>

namespace passivearm {

void Recording::Allocate(int samples, int n, int r) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  size = 0;
  time.setConstant(samples, nan);
  for (RowMatrix* m :
       {&state_q, &state_qd, &measured_q, &measured_qd, &tau, &tau_applied, &p, &measured_p}) {
    m->setConstant(samples, n, nan);
  }
  brake.setZero(samples, n);
  for (RowMatrix* m : {&ref_p, &ref_pd, &ref_pdd}) m->setConstant(samples, r, nan);
  ref_coordinate.setConstant(samples, r, -1);
  for (Eigen::VectorXd* v :
       {&singularity, &det_m2h1, &det_j, &kinetic_energy, &work_in, &work_loss, &lock_loss}) {
    v->setConstant(samples, nan);
  }
  control_status.setZero(samples);
  for (RecordedSeries& s : series) s.values.setConstant(samples, s.values.cols(), nan);
}

double Recording::BytesFor(double samples, int n, int r) {
  // time, 8 n-wide double fields, 3 r-wide, 7 scalars; brake (u8) n, ref_coordinate (i32) r,
  // control_status (int).
  const double per_sample = 8.0 * (1 + 8 * n + 3 * r + 7) + n + 4.0 * r + 4.0;
  return samples * per_sample;
}

int Recording::AddSeries(const std::string& path, const std::string& unit,
                         std::vector<std::string> columns) {
  int index = 0;
  while (index < static_cast<int>(series.size()) && series[index].path != path) ++index;
  if (index == static_cast<int>(series.size())) series.emplace_back();
  RecordedSeries& s = series[index];
  s.path = path;
  s.unit = unit;
  s.columns = std::move(columns);
  const Eigen::Index width = s.columns.empty() ? 1 : static_cast<Eigen::Index>(s.columns.size());
  s.values.setConstant(time.size(), width, std::numeric_limits<double>::quiet_NaN());
  return index;
}

const RecordedSeries* Recording::FindSeries(const std::string& path) const {
  for (const RecordedSeries& s : series) {
    if (s.path == path) return &s;
  }
  return nullptr;
}

namespace {
// topRows(...).eval() rather than conservativeResize, which trips a false -Wstringop-overflow
// in GCC 12 for row-major matrices.
template <typename M>
void KeepRows(M& m, int rows) {
  if (m.rows() == rows) return;  // a whole run: nothing to cut, nor to copy
  M kept = m.topRows(rows);
  m.swap(kept);
}
}  // namespace

void Recording::Truncate(int samples) {
  size = samples;
  KeepRows(time, samples);
  for (RowMatrix* m : {&state_q, &state_qd, &measured_q, &measured_qd, &tau, &tau_applied, &p,
                       &measured_p, &ref_p, &ref_pd, &ref_pdd}) {
    KeepRows(*m, samples);
  }
  KeepRows(brake, samples);
  KeepRows(ref_coordinate, samples);
  for (Eigen::VectorXd* v :
       {&singularity, &det_m2h1, &det_j, &kinetic_energy, &work_in, &work_loss, &lock_loss}) {
    KeepRows(*v, samples);
  }
  KeepRows(control_status, samples);
  for (RecordedSeries& s : series) {
    if (s.values.rows() >= samples) KeepRows(s.values, samples);
  }
}

}  // namespace passivearm
