#include "dense_solver_ops.hpp"

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "serial_vector_ops.hpp"

namespace passivearm {
namespace {

int Copy(SUNMatrix A, SUNMatrix B) {
  // B = A.
  if (SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B)) return SUNMAT_ILL_INPUT;
  const sunindextype size = SM_LDATA_D(A);
  const double* a = SM_DATA_D(A);
  double* b = SM_DATA_D(B);
  for (sunindextype k = 0; k < size; ++k) b[k] = a[k];
  return SUNMAT_SUCCESS;
}

// A = 0 (every entry, as the library's).
int Zero(SUNMatrix A) {
  double* a = SM_DATA_D(A);
  for (sunindextype k = 0, size = SM_LDATA_D(A); k < size; ++k) a[k] = 0.0;
  return SUNMAT_SUCCESS;
}

// A = c A + I.
int ScaleAddIdentity(sunrealtype c, SUNMatrix A) {
  const sunindextype rows = SM_ROWS_D(A), columns = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < columns; ++j) {
    double* column = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < rows; ++i) {
      column[i] *= c;
      if (i == j) column[i] += 1.0;
    }
  }
  return SUNMAT_SUCCESS;
}

// In-place LU with partial pivoting of the square column-major matrix `a` (columns a[j]):
// returns 0, or k + 1 if the k-th pivot is zero.
sunindextype Factor(double** a, sunindextype n, sunindextype* pivots) {
  for (sunindextype k = 0; k < n; ++k) {
    double* column_k = a[k];
    sunindextype pivot = k;
    for (sunindextype i = k + 1; i < n; ++i)
      if (std::abs(column_k[i]) > std::abs(column_k[pivot])) pivot = i;
    pivots[k] = pivot;
    if (column_k[pivot] == 0.0) return k + 1;
    if (pivot != k) {
      for (sunindextype j = 0; j < n; ++j) {
        const double t = a[j][pivot];
        a[j][pivot] = a[j][k];
        a[j][k] = t;
      }
    }
    const double reciprocal = 1.0 / column_k[k];
    for (sunindextype i = k + 1; i < n; ++i) column_k[i] *= reciprocal;
    for (sunindextype j = k + 1; j < n; ++j) {
      double* column_j = a[j];
      const double factor = column_j[k];
      if (factor == 0.0) continue;
      for (sunindextype i = k + 1; i < n; ++i) column_j[i] -= factor * column_k[i];
    }
  }
  return 0;
}

// Solves (LU) x = P b in place in b, from Factor's output. b never aliases a column, and the
// entry each inner loop scales by is read once: the compiler may vectorise (same arithmetic).
void Substitute(double* const* a, sunindextype n, const sunindextype* pivots,
                double* __restrict b) {
  for (sunindextype k = 0; k < n; ++k) {
    const sunindextype p = pivots[k];
    if (p != k) {
      const double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
  }
  for (sunindextype k = 0; k + 1 < n; ++k) {
    const double* __restrict column = a[k];
    const double bk = b[k];
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= column[i] * bk;
  }
  for (sunindextype k = n - 1; k > 0; --k) {
    const double* __restrict column = a[k];
    const double bk = b[k] / column[k];
    b[k] = bk;
    for (sunindextype i = 0; i < k; ++i) b[i] -= column[i] * bk;
  }
  b[0] /= a[0][0];
}

SUNLinearSolverContent_Dense Content(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content);
}

int Setup(SUNLinearSolver S, SUNMatrix A) {
  if (SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_COLUMNS_D(A)) {
    Content(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  Content(S)->last_flag = Factor(SM_COLS_D(A), SM_ROWS_D(A), Content(S)->pivots);
  return Content(S)->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int Solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype /*tol*/) {
  const sunindextype n = SM_ROWS_D(A);
  const double* rhs = SerialData(b);
  double* out = SerialData(x);
  if (out != rhs) {
    for (sunindextype i = 0; i < n; ++i) out[i] = rhs[i];
  }
  Substitute(SM_COLS_D(A), n, Content(S)->pivots, out);
  Content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// SUNMatClone_Dense makes a matrix with the library's operations: clones get these too.
SUNMatrix Clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B) InstallCompiledDenseMatrixOps(B);
  return B;
}

}  // namespace

void InstallCompiledDenseMatrixOps(SUNMatrix A) {
  A->ops->clone = Clone;
  A->ops->zero = Zero;
  A->ops->copy = Copy;
  A->ops->scaleaddi = ScaleAddIdentity;
}

void InstallCompiledDenseSolverOps(SUNLinearSolver S) {
  S->ops->setup = Setup;
  S->ops->solve = Solve;
}

}  // namespace passivearm

// The matrix and linear solver's generic entry points, for the reason given beside the vector
// ones (serial_vector_ops.cpp): the same table entries, and the library's answer where an
// optional one is missing.
SUNMatrix_ID SUNMatGetID(SUNMatrix A) { return A->ops->getid(A); }

int SUNMatZero(SUNMatrix A) { return A->ops->zero(A); }

int SUNMatCopy(SUNMatrix A, SUNMatrix B) { return A->ops->copy(A, B); }

int SUNMatScaleAddI(sunrealtype c, SUNMatrix A) { return A->ops->scaleaddi(c, A); }

SUNLinearSolver_Type SUNLinSolGetType(SUNLinearSolver S) { return S->ops->gettype(S); }

int SUNLinSolSetZeroGuess(SUNLinearSolver S, sunbooleantype on) {
  return S->ops->setzeroguess != nullptr ? S->ops->setzeroguess(S, on) : SUNLS_SUCCESS;
}

int SUNLinSolSetup(SUNLinearSolver S, SUNMatrix A) {
  return S->ops->setup != nullptr ? S->ops->setup(S, A) : SUNLS_SUCCESS;
}

int SUNLinSolSolve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol) {
  return S->ops->solve(S, A, x, b, tol);
}
