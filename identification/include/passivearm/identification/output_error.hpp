// Output-error identification by multiple shooting: the model, driven by the logged torques
// (held between samples), is simulated over short windows from free initial states, and the
// parameters and those states are fitted to the measured joint angles. Windows lie inside one
// brake segment (a braked passive joint is held); short windows keep the open-loop simulation
// of an unstable or drifting arm well-posed. Starts from the equation-error estimate.
#pragma once

#include "passivearm/identification/equation_error.hpp"

namespace passivearm::identification {

// The linear system of each Gauss-Newton (Levenberg-Marquardt) step.
enum class OutputErrorSolver {
  // The Schur complement: every window's residuals see the parameters and that window's own
  // initial state only, so the states are eliminated window by window and a p x p system is
  // left (time and memory linear in the log's length).
  kSchur,
  // A dense QR of the whole Jacobian, rows x (p + 2n per window): the reference, the same
  // minimum, in time and memory growing much faster than the log (bench_fit's ratios).
  kDenseQr,
};

struct OutputErrorOptions {
  double window = 0.4;     // s per shooting window
  double substep = 0.001;  // s, RK4 step of the simulation
  int max_iterations = 30;
  OutputErrorSolver linear_solver = OutputErrorSolver::kSchur;
  void Validate() const;
};

// `start`: the whole parametrisation vector to start from (e.g. FitResult::full of the
// equation-error fit); fits the same free entries as `ee` (whose priors also apply).
FitResult FitOutputError(const Model& model, const Parametrization& set,
                         const Eigen::VectorXd& start, const std::vector<IdentificationLog>& logs,
                         const EquationErrorOptions& ee, const OutputErrorOptions& options);

}  // namespace passivearm::identification
