// Compiled replacements for the dense matrix and linear-solver operations of CVODE's BDF path.
//
// The same reason as serial_vector_ops.hpp: Debian 12's SUNDIALS 6.4.1 is built without
// optimisation, and on the plant's small systems its dense LU (factor once per Jacobian, solve
// at every Newton iteration) and the matrix copy and I − γJ update took a fifth of a stiff
// run's time. The matrix given to CVODE gets a clone operation that installs them on its clones
// too (the library's own makes clones with its operations), which covers the saved Jacobian. The
// kernels do the library's arithmetic in the same order (partial pivoting by the first largest
// magnitude, multipliers scaled by the pivot's reciprocal, the triangular solves column by column),
// so results are bit for bit those of SUNLinSol_Dense and SUNMatrix_Dense
// (dense_solver_ops_test.cpp). Private to core: only the integrator (and its test) includes it.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace passivearm {

// Replaces clone, copy and scaleaddi of a dense matrix `A`.
void InstallCompiledDenseMatrixOps(SUNMatrix A);
// Replaces setup (LU factorisation) and solve of a SUNLinSol_Dense solver.
void InstallCompiledDenseSolverOps(SUNLinearSolver S);

}  // namespace passivearm
