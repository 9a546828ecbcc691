// Compiled replacements for the solve and counters of SUNDIALS' fixed-point nonlinear solver,
// the one CVODE's Adams path iterates with.
//
// The same reason as serial_vector_ops.hpp: Debian 12's SUNDIALS 6.4.1 is built without
// optimisation, and CVODE calls the solver and its three counters at every step. Without
// acceleration (m = 0) an iteration is two copies and one difference, so any implementation's
// iterates are bit for bit the library's; what must match besides is the control flow, which
// follows the library's 6.4.1 solve: counters reset per solve, the iteration index CVODE's
// convergence test reads, a failed system evaluation counted as a recoverable convergence
// failure (fixed_point_solver_ops_test.cpp checks all of it against the library). Private to
// core: only the integrator (and its test) includes it.
#pragma once

#include <sundials/sundials_nonlinearsolver.h>

namespace passivearm {

// Replaces solve and the iteration and failure counters of a SUNNonlinSol_FixedPoint solver
// made with m = 0; a solver with Anderson acceleration keeps the library's operations.
void InstallCompiledFixedPointOps(SUNNonlinearSolver S);

}  // namespace passivearm
