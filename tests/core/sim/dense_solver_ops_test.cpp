// The compiled dense kernels against SUNDIALS' own: the matrix copy and c A + I, and the LU
// factorisation and solve of SUNLinSol_Dense, bit for bit, on random, pivoting-heavy and
// singular matrices.
#include "dense_solver_ops.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>

#include "passivearm/model/random.hpp"
#include "sundials_entry_points.hpp"

namespace passivearm {
namespace {

class DenseSolverOps : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override { SUNContext_Free(&ctx_); }

  static bool SameBits(SUNMatrix a, SUNMatrix b) {
    return std::memcmp(SM_DATA_D(a), SM_DATA_D(b), SM_LDATA_D(a) * sizeof(double)) == 0;
  }
  // Factors and solves one matrix with both implementations; every intermediate bit for bit.
  void Compare(int n, bool singular, bool small_diagonal) {
    SUNMatrix ref = SUNDenseMatrix(n, n, ctx_), ours = SUNDenseMatrix(n, n, ctx_);
    InstallCompiledDenseMatrixOps(ours);
    SUNMatrix ours_clone = SUNMatClone(ours);  // as CVODE makes its saved Jacobian
    N_Vector y = N_VNew_Serial(n, ctx_);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        double v = rng_.Uniform(-2.0, 2.0);
        if (small_diagonal && i == j) v *= 1e-9;                        // forces row swaps
        if (singular && j == n - 1) v = SM_ELEMENT_D(ref, i, 0) * 3.0;  // a dependent column
        SM_ELEMENT_D(ref, i, j) = v;
        SM_ELEMENT_D(ours, i, j) = v;
      }
    }
    SUNMatrix ref_copy = SUNMatClone(ref);
    // Zero, on copies of the random entries (the clones' data is uninitialised).
    ASSERT_EQ(SUNMatCopy(ref, ref_copy), 0);
    ASSERT_EQ(SUNMatCopy(ours, ours_clone), 0);
    ASSERT_EQ(SUNMatZero(ref_copy), 0);
    ASSERT_EQ(SUNMatZero(ours_clone), 0);
    EXPECT_TRUE(SameBits(ref_copy, ours_clone)) << "zero, n " << n;
    EXPECT_EQ(SM_ELEMENT_D(ours_clone, n - 1, n - 1), 0.0);
    EXPECT_NE(ours_clone->ops->zero, ref->ops->zero);
    ASSERT_EQ(SUNMatCopy(ref, ref_copy), 0);
    ASSERT_EQ(SUNMatCopy(ours, ours_clone), 0);
    EXPECT_TRUE(SameBits(ref_copy, ours_clone));
    // The clone carries the compiled operations (CVODE copies the saved Jacobian back).
    EXPECT_EQ(ours_clone->ops->copy, ours->ops->copy);
    EXPECT_EQ(ours_clone->ops->scaleaddi, ours->ops->scaleaddi);
    EXPECT_NE(ours->ops->copy, ref->ops->copy);
    const double gamma = -rng_.Uniform(0.01, 1.0);
    ASSERT_EQ(SUNMatScaleAddI(gamma, ref), 0);
    ASSERT_EQ(SUNMatScaleAddI(gamma, ours), 0);
    EXPECT_TRUE(SameBits(ref, ours)) << "c A + I, n " << n;
    if (singular) {  // make it singular again after the identity was added
      for (int i = 0; i < n; ++i) {
        SM_ELEMENT_D(ref, i, n - 1) = 3.0 * SM_ELEMENT_D(ref, i, 0);
        SM_ELEMENT_D(ours, i, n - 1) = 3.0 * SM_ELEMENT_D(ours, i, 0);
      }
    }
    SUNLinearSolver ref_solver = SUNLinSol_Dense(y, ref, ctx_);
    SUNLinearSolver our_solver = SUNLinSol_Dense(y, ours, ctx_);
    InstallCompiledDenseSolverOps(our_solver);
    const int ref_flag = SUNLinSolSetup(ref_solver, ref);
    const int our_flag = SUNLinSolSetup(our_solver, ours);
    EXPECT_EQ(our_flag, ref_flag) << "n " << n;
    EXPECT_EQ(SUNLinSolLastFlag(our_solver), SUNLinSolLastFlag(ref_solver));
    EXPECT_TRUE(SameBits(ref, ours)) << "LU factors, n " << n;
    if (ref_flag == 0) {
      auto pivots = [](SUNLinearSolver s) {
        return static_cast<SUNLinearSolverContent_Dense>(s->content)->pivots;
      };
      EXPECT_EQ(std::memcmp(pivots(ref_solver), pivots(our_solver), n * sizeof(sunindextype)), 0);
      N_Vector b = N_VNew_Serial(n, ctx_), x_ref = N_VClone(b), x_ours = N_VClone(b);
      for (int i = 0; i < n; ++i) NV_Ith_S(b, i) = rng_.Uniform(-1.0, 1.0);
      ASSERT_EQ(SUNLinSolSolve(ref_solver, ref, x_ref, b, 0.0), 0);
      ASSERT_EQ(SUNLinSolSolve(our_solver, ours, x_ours, b, 0.0), 0);
      EXPECT_EQ(std::memcmp(NV_DATA_S(x_ref), NV_DATA_S(x_ours), n * sizeof(double)), 0);
      ASSERT_EQ(SUNLinSolSolve(our_solver, ours, b, b, 0.0), 0);  // in place, as CVODE calls it
      EXPECT_EQ(std::memcmp(NV_DATA_S(x_ref), NV_DATA_S(b), n * sizeof(double)), 0);
      N_VDestroy(b);
      N_VDestroy(x_ref);
      N_VDestroy(x_ours);
    } else {
      EXPECT_EQ(our_flag, SUNLS_LUFACT_FAIL);
    }
    SUNLinSolFree(ref_solver);
    SUNLinSolFree(our_solver);
    SUNMatDestroy(ref);
    SUNMatDestroy(ref_copy);
    SUNMatDestroy(ours);
    SUNMatDestroy(ours_clone);
    N_VDestroy(y);
  }

  Random rng_{7};
  SUNContext ctx_ = nullptr;
};

TEST_F(DenseSolverOps, MatchTheLibraryBitForBit) {
  for (int n = 1; n <= 12; ++n) {
    for (int trial = 0; trial < 20; ++trial) Compare(n, false, trial % 2 == 1);
  }
}

TEST_F(DenseSolverOps, ReportASingularMatrixAsTheLibraryDoes) {
  for (int n = 2; n <= 8; ++n) Compare(n, true, false);
}

// The matrix and linear solver's generic entry points the program defines
// (dense_solver_ops.cpp): bound first, and answering as the library's own where an optional
// table entry is missing.
TEST_F(DenseSolverOps, EntryPointsAreBoundAndAnswerAsTheLibrarysDo) {
  testing::ExpectBoundToTheProgram(
      {{"SUNMatGetID", reinterpret_cast<void*>(&SUNMatGetID)},
       {"SUNMatZero", reinterpret_cast<void*>(&SUNMatZero)},
       {"SUNMatCopy", reinterpret_cast<void*>(&SUNMatCopy)},
       {"SUNMatScaleAddI", reinterpret_cast<void*>(&SUNMatScaleAddI)},
       {"SUNLinSolGetType", reinterpret_cast<void*>(&SUNLinSolGetType)},
       {"SUNLinSolSetZeroGuess", reinterpret_cast<void*>(&SUNLinSolSetZeroGuess)},
       {"SUNLinSolSetup", reinterpret_cast<void*>(&SUNLinSolSetup)},
       {"SUNLinSolSolve", reinterpret_cast<void*>(&SUNLinSolSolve)}});
  using IdFn = SUNMatrix_ID (*)(SUNMatrix);
  using TypeFn = SUNLinearSolver_Type (*)(SUNLinearSolver);
  using GuessFn = int (*)(SUNLinearSolver, sunbooleantype);
  using SetupFn = int (*)(SUNLinearSolver, SUNMatrix);
  const auto id = testing::LibraryEntryPointAs<IdFn>("SUNMatGetID");
  const auto type = testing::LibraryEntryPointAs<TypeFn>("SUNLinSolGetType");
  const auto guess = testing::LibraryEntryPointAs<GuessFn>("SUNLinSolSetZeroGuess");
  const auto setup = testing::LibraryEntryPointAs<SetupFn>("SUNLinSolSetup");
  ASSERT_TRUE(id && type && guess && setup);
  SUNMatrix A = SUNDenseMatrix(3, 3, ctx_);
  N_Vector y = N_VNew_Serial(3, ctx_);
  SUNLinearSolver S = SUNLinSol_Dense(y, A, ctx_);
  EXPECT_EQ(SUNMatGetID(A), id(A));
  EXPECT_EQ(SUNMatGetID(A), SUNMATRIX_DENSE);
  EXPECT_EQ(SUNLinSolGetType(S), type(S));
  EXPECT_EQ(SUNLinSolGetType(S), SUNLINEARSOLVER_DIRECT);
  // The dense solver has no zero-guess entry: both answer success.
  ASSERT_EQ(S->ops->setzeroguess, nullptr);
  EXPECT_EQ(SUNLinSolSetZeroGuess(S, SUNTRUE), guess(S, SUNTRUE));
  EXPECT_EQ(SUNLinSolSetZeroGuess(S, SUNTRUE), SUNLS_SUCCESS);
  // Without a setup entry, the same: success, and nothing done to A.
  for (int k = 0; k < 9; ++k) SM_DATA_D(A)[k] = k == 4 ? 0.0 : 1.0;  // singular
  S->ops->setup = nullptr;
  EXPECT_EQ(SUNLinSolSetup(S, A), setup(S, A));
  EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS);
  EXPECT_EQ(SM_DATA_D(A)[4], 0.0);
  SUNLinSolFree(S);
  N_VDestroy(y);
  SUNMatDestroy(A);
}

}  // namespace
}  // namespace passivearm
