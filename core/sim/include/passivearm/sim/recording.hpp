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
  // Online adaptation (empty without it), filled by the caller's per-sample hook
  // (LoopParts::on_sample): the estimate per sample, the covariance trace, the excitation.
  std::vector<std::string> adaptation_names;
  RowMatrix adaptation_estimate;
  Eigen::VectorXd adaptation_trace, adaptation_excitation;
  Eigen::VectorXd adaptation_truth;    // the plant's values after its last event
  double adaptation_truth_from = 0.0;  // s, that event's time

  void Allocate(int samples, int n, int r);
  void Truncate(int samples);  // keeps the first `samples`
};

}  // namespace passivearm
