// The arrays of one run, preallocated from duration / sample_time and filled sample by sample.
// Matrices are N x (n or r), row-major, so that they map onto HDF5 datasets directly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixU8 = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixI = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// An extension of the record: a per-sample signal that the caller of the loop adds and fills
// from LoopParts::on_sample (an adaptive law's estimate, a user's own signals). Result files
// write it at `path` with its unit and, for several columns, their names.
struct RecordedSeries {
  std::string path;                  // e.g. "/adaptation/theta"
  std::string unit;                  // e.g. "N m"
  std::vector<std::string> columns;  // one name per column; empty: one value per sample
  RowMatrix values;                  // samples x max(1, columns.size()), NaN until filled
};

struct Recording {
  int size = 0;  // samples filled
  Eigen::VectorXd time;
  RowMatrix state_q, state_qd;        // true plant
  RowMatrix measured_q, measured_qd;  // what the controller saw
  RowMatrix tau;                      // commanded at t_k, 0 on passive joints
  RowMatrix tau_applied;              // acted on the plant over [t_k, t_{k+1})
  RowMatrixU8 brake;                  // 1 = engaged
  RowMatrix p, measured_p;            // operational coordinates, true and measured
  RowMatrix ref_p, ref_pd, ref_pdd;   // reference of the controlled coordinates
  RowMatrixI ref_coordinate;          // index into p of each controlled coordinate
  Eigen::VectorXd singularity, det_m2h1, det_j;
  Eigen::VectorXi control_status;  // ControlStatus of the law at each sample
  Eigen::VectorXd kinetic_energy, work_in, work_loss, lock_loss;
  std::vector<std::string> coordinate_names;
  IntegratorStats integrator;
  std::vector<RecordedSeries> series;  // extensions, in the order they were added

  // Sizes every field, the series' included, for `samples`, all NaN (brake 0, status 0).
  void Allocate(int samples, int n, int r);
  // The bytes Allocate takes for the core fields (extensions not counted).
  static double BytesFor(double samples, int n, int r);
  void Truncate(int samples);  // keeps the first `samples`
  // Adds a series (or starts afresh the one at the same path), sized like `time`; returns its
  // index in `series`.
  int AddSeries(const std::string& path, const std::string& unit,
                std::vector<std::string> columns = {});
  // The series at `path`, or null.
  const RecordedSeries* FindSeries(const std::string& path) const;
};

}  // namespace passivearm
