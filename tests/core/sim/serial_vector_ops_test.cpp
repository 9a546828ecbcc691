// The compiled vector kernels against SUNDIALS' own serial ones: every operation, with the
// special coefficients and the aliasing the serial code treats separately, bit for bit, at the
// plant's length 4 (the kernels with the length fixed at compile time) and at another (7).
#include "serial_vector_ops.hpp"

#include <gtest/gtest.h>
#include <sundials/sundials_context.h>

#include <cstring>
#include <vector>

#include "passivearm/model/random.hpp"
#include "sundials_entry_points.hpp"

namespace passivearm {
namespace {

constexpr int kVectors = 6;

class SerialVectorOps : public ::testing::TestWithParam<int> {
 protected:
  const int kLength = GetParam();
  void SetUp() override {
    ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0);
    N_Vector templ = N_VNew_Serial(kLength, ctx_);
    InstallCompiledSerialOps(templ);
    for (int k = 0; k < kVectors; ++k) {
      ref_.push_back(N_VNew_Serial(kLength, ctx_));
      ours_.push_back(N_VClone(templ));  // a clone, as CVODE makes them
    }
    N_VDestroy(templ);
    Fill();
  }
  void TearDown() override {
    for (N_Vector v : ref_) N_VDestroy(v);
    for (N_Vector v : ours_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  // Same random data in both sets (one entry exactly zero, for InvTest).
  void Fill() {
    for (int k = 0; k < kVectors; ++k) {
      for (int i = 0; i < kLength; ++i) {
        const double v = (k == 2 && i == 3) ? 0.0 : rng_.Uniform(-3.0, 3.0);
        NV_Ith_S(ref_[k], i) = v;
        NV_Ith_S(ours_[k], i) = v;
      }
    }
  }
  // Two sets of vectors hold the same bits (by default the library's and the compiled ones).
  void ExpectSame(const char* what) { ExpectSame(ref_, ours_, what); }
  void ExpectSame(const std::vector<N_Vector>& a, const std::vector<N_Vector>& b,
                  const char* what) {
    for (int k = 0; k < kVectors; ++k) {
      EXPECT_EQ(std::memcmp(NV_DATA_S(a[k]), NV_DATA_S(b[k]), kLength * sizeof(double)), 0)
          << what << ", vector " << k;
    }
  }
  static void ExpectBits(double a, double b, const char* what) {
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
  }

  Random rng_{99};
  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> ref_, ours_;
};

TEST_P(SerialVectorOps, ClonesCarryTheCompiledOperations) {
  N_Vector templ = N_VNew_Serial(kLength, ctx_);
  const auto serial_linear_sum = templ->ops->nvlinearsum;
  InstallCompiledSerialOps(templ);
  EXPECT_NE(ours_[0]->ops->nvlinearsum, serial_linear_sum);
  EXPECT_EQ(ours_[0]->ops->nvlinearsum, templ->ops->nvlinearsum);
  EXPECT_EQ(ref_[0]->ops->nvlinearsum, serial_linear_sum);
  // Length 4 gets kernels of its own (the other length the general ones), so the comparisons
  // below run those.
  N_Vector other = N_VNew_Serial(kLength == 4 ? 7 : 4, ctx_);
  InstallCompiledSerialOps(other);
  EXPECT_NE(other->ops->nvlinearsum, templ->ops->nvlinearsum);
  EXPECT_NE(other->ops->nvwrmsnorm, templ->ops->nvwrmsnorm);
  N_VDestroy(other);
  N_VDestroy(templ);
}

TEST_P(SerialVectorOps, LinearSumInEveryCase) {
  const double c = rng_.Uniform(0.5, 2.0), d = -rng_.Uniform(0.5, 2.0);
  // With signed zeros, where a formula that differs from the library's would show.
  const double pairs[][2] = {{1, 1},    {1, -1},   {-1, 1}, {1, c}, {c, 1},  {-1, c},
                             {c, -1},   {c, c},    {c, -c}, {c, d}, {0, c},  {-1, -1},
                             {0, -0.0}, {-0.0, 0}, {0, 0},  {c, 0}, {-c, c}, {1, 0}};
  for (const auto& ab : pairs) {
    for (int alias = 0; alias < 3; ++alias) {  // z separate, z == x, z == y
      const int z = alias == 0 ? 2 : alias == 1 ? 0 : 1;
      N_VLinearSum_Serial(ab[0], ref_[0], ab[1], ref_[1], ref_[z]);
      N_VLinearSum(ab[0], ours_[0], ab[1], ours_[1], ours_[z]);
      ExpectSame("LinearSum");
      Fill();
    }
  }
}

TEST_P(SerialVectorOps, ElementwiseOperations) {
  for (double c : {1.0, -1.0, 0.37}) {
    N_VScale_Serial(c, ref_[0], ref_[1]);
    N_VScale(c, ours_[0], ours_[1]);
    N_VScale_Serial(c, ref_[3], ref_[3]);
    N_VScale(c, ours_[3], ours_[3]);
    ExpectSame("Scale");
  }
  N_VConst_Serial(0.25, ref_[4]);
  N_VConst(0.25, ours_[4]);
  N_VProd_Serial(ref_[0], ref_[1], ref_[5]);
  N_VProd(ours_[0], ours_[1], ours_[5]);
  N_VDiv_Serial(ref_[0], ref_[1], ref_[5]);
  N_VDiv(ours_[0], ours_[1], ours_[5]);
  N_VAbs_Serial(ref_[0], ref_[4]);
  N_VAbs(ours_[0], ours_[4]);
  N_VInv_Serial(ref_[1], ref_[4]);
  N_VInv(ours_[1], ours_[4]);
  N_VAddConst_Serial(ref_[0], -0.5, ref_[4]);
  N_VAddConst(ours_[0], -0.5, ours_[4]);
  N_VCompare_Serial(1.5, ref_[0], ref_[5]);
  N_VCompare(1.5, ours_[0], ours_[5]);
  ExpectSame("elementwise");
  // The zero entry of vector 2: InvTest reports it and leaves that entry alone.
  EXPECT_EQ(N_VInvTest_Serial(ref_[2], ref_[4]), N_VInvTest(ours_[2], ours_[4]));
  EXPECT_EQ(N_VInvTest(ours_[2], ours_[4]), SUNFALSE);
  EXPECT_EQ(N_VInvTest(ours_[0], ours_[5]), N_VInvTest_Serial(ref_[0], ref_[5]));
  ExpectSame("InvTest");
}

TEST_P(SerialVectorOps, Reductions) {
  ExpectBits(N_VWrmsNorm_Serial(ref_[0], ref_[1]), N_VWrmsNorm(ours_[0], ours_[1]), "WrmsNorm");
  ExpectBits(N_VWSqrSumLocal_Serial(ref_[0], ref_[1]), N_VWSqrSumLocal(ours_[0], ours_[1]),
             "WSqrSumLocal");
  ExpectBits(N_VMaxNorm_Serial(ref_[3]), N_VMaxNorm(ours_[3]), "MaxNorm");
  ExpectBits(N_VMin_Serial(ref_[3]), N_VMin(ours_[3]), "Min");
}

TEST_P(SerialVectorOps, FusedAndArrayOperations) {
  double c[] = {1.0, 0.3, -1.7, 2.2, 0.9};
  for (int count = 1; count <= 5; ++count) {
    for (int mode = 0; mode < 3; ++mode) {  // z separate; z == X[0] with c0 = 1; z == X[0]
      c[0] = mode == 1 ? 1.0 : 0.6;
      N_Vector Xr[5], Xo[5];
      for (int k = 0; k < count; ++k) {
        Xr[k] = ref_[k];
        Xo[k] = ours_[k];
      }
      N_Vector zr = mode == 0 ? ref_[5] : ref_[0], zo = mode == 0 ? ours_[5] : ours_[0];
      N_VLinearCombination_Serial(count, c, Xr, zr);
      N_VLinearCombination(count, c, Xo, zo);
      ExpectSame("LinearCombination");
      Fill();
    }
  }
  for (int count = 1; count <= 3; ++count) {
    for (bool in_place : {false, true}) {
      N_Vector Yr[3] = {ref_[1], ref_[2], ref_[3]}, Yo[3] = {ours_[1], ours_[2], ours_[3]};
      N_Vector Zr[3] = {ref_[4], ref_[5], ref_[2]}, Zo[3] = {ours_[4], ours_[5], ours_[2]};
      N_VScaleAddMulti_Serial(count, c + 1, ref_[0], Yr, in_place ? Yr : Zr);
      N_VScaleAddMulti(count, c + 1, ours_[0], Yo, in_place ? Yo : Zo);
      ExpectSame("ScaleAddMulti");
      Fill();
      N_VScaleVectorArray_Serial(count, c + 1, Yr, in_place ? Yr : Zr);
      N_VScaleVectorArray(count, c + 1, Yo, in_place ? Yo : Zo);
      ExpectSame("ScaleVectorArray");
      Fill();
    }
  }
}

TEST(SundialsEntryPoints, TheProgramsVectorOnesAreTheOnesBound) {
  testing::ExpectBoundToTheProgram(
      {{"N_VLinearSum", reinterpret_cast<void*>(&N_VLinearSum)},
       {"N_VConst", reinterpret_cast<void*>(&N_VConst)},
       {"N_VScale", reinterpret_cast<void*>(&N_VScale)},
       {"N_VAbs", reinterpret_cast<void*>(&N_VAbs)},
       {"N_VInv", reinterpret_cast<void*>(&N_VInv)},
       {"N_VAddConst", reinterpret_cast<void*>(&N_VAddConst)},
       {"N_VWrmsNorm", reinterpret_cast<void*>(&N_VWrmsNorm)},
       {"N_VLinearCombination", reinterpret_cast<void*>(&N_VLinearCombination)},
       {"N_VScaleAddMulti", reinterpret_cast<void*>(&N_VScaleAddMulti)},
       {"N_VScaleVectorArray", reinterpret_cast<void*>(&N_VScaleVectorArray)}});
}

// Ours against the library's own entry points on the serial implementation's vectors, whose
// fused and array operations are missing from the table (the entry points' fallback loops).
TEST_P(SerialVectorOps, EntryPointsDoWhatTheLibrarysDo) {
  using LinearSumFn = void (*)(double, N_Vector, double, N_Vector, N_Vector);
  using ScaleFn = void (*)(double, N_Vector, N_Vector);
  using ConstFn = void (*)(double, N_Vector);
  using UnaryFn = void (*)(N_Vector, N_Vector);
  using AddConstFn = void (*)(N_Vector, double, N_Vector);
  using NormFn = double (*)(N_Vector, N_Vector);
  using CombinationFn = int (*)(int, double*, N_Vector*, N_Vector);
  using MultiFn = int (*)(int, double*, N_Vector, N_Vector*, N_Vector*);
  using ArrayFn = int (*)(int, double*, N_Vector*, N_Vector*);
  const auto linear_sum = testing::LibraryEntryPointAs<LinearSumFn>("N_VLinearSum");
  const auto scale = testing::LibraryEntryPointAs<ScaleFn>("N_VScale");
  const auto constant = testing::LibraryEntryPointAs<ConstFn>("N_VConst");
  const auto abs = testing::LibraryEntryPointAs<UnaryFn>("N_VAbs");
  const auto inv = testing::LibraryEntryPointAs<UnaryFn>("N_VInv");
  const auto add_const = testing::LibraryEntryPointAs<AddConstFn>("N_VAddConst");
  const auto norm = testing::LibraryEntryPointAs<NormFn>("N_VWrmsNorm");
  const auto combination = testing::LibraryEntryPointAs<CombinationFn>("N_VLinearCombination");
  const auto multi = testing::LibraryEntryPointAs<MultiFn>("N_VScaleAddMulti");
  const auto array = testing::LibraryEntryPointAs<ArrayFn>("N_VScaleVectorArray");
  ASSERT_TRUE(linear_sum && scale && constant && abs && inv && add_const && norm && combination &&
              multi && array);
  ASSERT_EQ(ref_[0]->ops->nvscaleaddmulti, nullptr) << "the serial vectors' fused ops are off";
  ASSERT_EQ(ref_[0]->ops->nvscalevectorarray, nullptr);
  ASSERT_EQ(ref_[0]->ops->nvlinearcombination, nullptr);
  // The same calls on two copies of the serial vectors: ref_ by the library, a second set by
  // the program's entry points.
  std::vector<N_Vector> mine;
  for (int k = 0; k < kVectors; ++k) mine.push_back(N_VClone(ref_[k]));
  auto copy = [&] {
    for (int k = 0; k < kVectors; ++k) N_VScale_Serial(1.0, ref_[k], mine[k]);
  };
  auto expect_same = [&](const char* what) { ExpectSame(ref_, mine, what); };
  copy();
  linear_sum(0.3, ref_[0], -1.0, ref_[1], ref_[2]);
  N_VLinearSum(0.3, mine[0], -1.0, mine[1], mine[2]);
  linear_sum(1.0, ref_[3], 2.5, ref_[4], ref_[3]);
  N_VLinearSum(1.0, mine[3], 2.5, mine[4], mine[3]);
  scale(-0.7, ref_[0], ref_[5]);
  N_VScale(-0.7, mine[0], mine[5]);
  constant(0.125, ref_[4]);
  N_VConst(0.125, mine[4]);
  expect_same("LinearSum, Scale, Const");
  abs(ref_[1], ref_[5]);
  N_VAbs(mine[1], mine[5]);
  inv(ref_[0], ref_[4]);
  N_VInv(mine[0], mine[4]);
  add_const(ref_[3], -0.25, ref_[3]);
  N_VAddConst(mine[3], -0.25, mine[3]);
  expect_same("Abs, Inv, AddConst");
  ExpectBits(norm(ref_[0], ref_[1]), N_VWrmsNorm(mine[0], mine[1]), "WrmsNorm");
  double a[] = {0.3, -1.7, 2.2};
  for (int count = 1; count <= 3; ++count) {
    N_Vector Xr[3] = {ref_[1], ref_[2], ref_[3]}, Xm[3] = {mine[1], mine[2], mine[3]};
    for (bool into_first : {false, true}) {  // z separate, z == X[0]
      EXPECT_EQ(combination(count, a, Xr, into_first ? Xr[0] : ref_[5]),
                N_VLinearCombination(count, a, Xm, into_first ? Xm[0] : mine[5]));
      expect_same("LinearCombination");
    }
  }
  for (int count = 1; count <= 3; ++count) {
    for (bool in_place : {false, true}) {
      N_Vector Yr[3] = {ref_[1], ref_[2], ref_[3]}, Ym[3] = {mine[1], mine[2], mine[3]};
      N_Vector Zr[3] = {ref_[4], ref_[5], ref_[2]}, Zm[3] = {mine[4], mine[5], mine[2]};
      EXPECT_EQ(multi(count, a, ref_[0], Yr, in_place ? Yr : Zr),
                N_VScaleAddMulti(count, a, mine[0], Ym, in_place ? Ym : Zm));
      expect_same("ScaleAddMulti");
      EXPECT_EQ(array(count, a, Yr, in_place ? Yr : Zr),
                N_VScaleVectorArray(count, a, Ym, in_place ? Ym : Zm));
      expect_same("ScaleVectorArray");
    }
  }
  // And on the compiled vectors, whose table has every entry (the plant's length inlined):
  // the library's entry points on ours_, the program's on clones of them.
  std::vector<N_Vector> compiled;
  for (int k = 0; k < kVectors; ++k) {
    compiled.push_back(N_VClone(ours_[k]));
    N_VScale_Serial(1.0, ours_[k], compiled[k]);
  }
  N_Vector Y[2] = {ours_[1], ours_[2]}, Yc[2] = {compiled[1], compiled[2]};
  linear_sum(0.3, ours_[0], -0.3, ours_[1], ours_[2]);
  multi(2, a, ours_[0], Y, Y);
  array(2, a, Y, Y);
  N_VLinearSum(0.3, compiled[0], -0.3, compiled[1], compiled[2]);
  N_VScaleAddMulti(2, a, compiled[0], Yc, Yc);
  N_VScaleVectorArray(2, a, Yc, Yc);
  ExpectSame(ours_, compiled, "compiled vectors");
  ExpectBits(norm(ours_[0], ours_[1]), N_VWrmsNorm(compiled[0], compiled[1]), "compiled norm");
  for (N_Vector v : compiled) N_VDestroy(v);
  for (N_Vector v : mine) N_VDestroy(v);
}

INSTANTIATE_TEST_SUITE_P(Lengths, SerialVectorOps, ::testing::Values(4, 7));

}  // namespace
}  // namespace passivearm
