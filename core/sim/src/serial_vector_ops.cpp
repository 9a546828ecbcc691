#include "serial_vector_ops.hpp"

#include <cmath>

namespace passivearm {
namespace {

using Real = sunrealtype;

inline sunindextype Length(N_Vector v) { return NV_LENGTH_S(v); }

// A kernel's length: N > 0 known at compile time (the plant's 4 states: the loops unroll, the
// arithmetic and its order stay the same), N = 0 the vector's own.
template <int N>
inline sunindextype Size(N_Vector v) {
  return N > 0 ? N : Length(v);
}

// z = a x + b y with the serial implementation's results. Its case analysis (x + y, x − y,
// y += a x, c v1 ± v2, ...) gives the bits of a x + b y in every case where a or b is ±1, since
// multiplying by ±1 is exact and IEEE addition commutes; only a = b and a = −b, met after
// those, compute differently (a (x + y), a (x − y)). So one formula and those two remain.
//
// a = 1 is tested first: CVODE's prediction and its undoing after a failed step call
// z = x ± y q(q + 1)/2 times a step, and 1 · x is x, so x + b y is the formula's value. At a
// fixed length the result is computed whole before it is stored: z may be x, and the compiler
// then needs no test for a partial overlap.
template <int N>
[[gnu::always_inline]] inline void LinearSum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  const Real* xd = SerialData(x);
  const Real* yd = SerialData(y);
  Real* zd = SerialData(z);
  const sunindextype n = Size<N>(z);
  if (a == 1.0) {
    if constexpr (N > 0) {
      Real sum[N];
      for (int i = 0; i < N; ++i) sum[i] = xd[i] + b * yd[i];
      for (int i = 0; i < N; ++i) zd[i] = sum[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b * yd[i];
    }
    return;
  }
  const bool unit = a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

template <int N>
void Const(Real c, N_Vector z) {
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = c;
}

template <int N>
void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const Real *xd = SerialData(x), *yd = SerialData(y);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = xd[i] * yd[i];
}

template <int N>
void Div(N_Vector x, N_Vector y, N_Vector z) {
  const Real *xd = SerialData(x), *yd = SerialData(y);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = xd[i] / yd[i];
}

template <int N>
void Scale(Real c, N_Vector x, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  const sunindextype n = Size<N>(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

template <int N>
void Abs(N_Vector x, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = std::abs(xd[i]);
}

template <int N>
void Inv(N_Vector x, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = 1.0 / xd[i];
}

template <int N>
void AddConst(N_Vector x, Real b, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = xd[i] + b;
}

template <int N>
Real MaxNorm(N_Vector x) {
  const Real* xd = SerialData(x);
  Real max = 0.0;
  for (sunindextype i = 0, n = Size<N>(x); i < n; ++i) {
    if (std::abs(xd[i]) > max) max = std::abs(xd[i]);
  }
  return max;
}

template <int N>
Real WSqrSumLocal(N_Vector x, N_Vector w) {
  const Real *xd = SerialData(x), *wd = SerialData(w);
  Real sum = 0.0;
  for (sunindextype i = 0, n = Size<N>(x); i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

template <int N>
[[gnu::always_inline]] inline Real WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSumLocal<N>(x, w) / static_cast<Real>(Size<N>(x)));
}

template <int N>
Real Min(N_Vector x) {
  const Real* xd = SerialData(x);
  Real min = xd[0];
  for (sunindextype i = 1, n = Size<N>(x); i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

template <int N>
void Compare(Real c, N_Vector x, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  for (sunindextype i = 0, n = Size<N>(z); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

template <int N>
sunbooleantype InvTest(N_Vector x, N_Vector z) {
  const Real* xd = SerialData(x);
  Real* zd = SerialData(z);
  bool no_zero = true;
  for (sunindextype i = 0, n = Size<N>(x); i < n; ++i) {
    if (xd[i] == 0.0) {
      no_zero = false;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero ? SUNTRUE : SUNFALSE;
}

template <int N>
int LinearCombination(int count, Real* c, N_Vector* X, N_Vector z) {
  if (count < 1) return -1;
  if (count == 1) {
    Scale<N>(c[0], X[0], z);
    return 0;
  }
  if (count == 2) {
    LinearSum<N>(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  Real* zd = SerialData(z);
  const sunindextype n = Size<N>(z);
  if (X[0] == z && c[0] == 1.0) {
    for (int k = 1; k < count; ++k) {
      const Real* xd = SerialData(X[k]);
      for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * xd[i];
    }
    return 0;
  }
  if (X[0] == z) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c[0];
  } else {
    const Real* xd = SerialData(X[0]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * xd[i];
  }
  for (int k = 1; k < count; ++k) {
    const Real* xd = SerialData(X[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * xd[i];
  }
  return 0;
}

template <int N>
int ScaleAddMulti(int count, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (count < 1) return -1;
  if (count == 1) {
    LinearSum<N>(a[0], x, 1.0, Y[0], Z[0]);
    return 0;
  }
  const Real* xd = SerialData(x);
  const sunindextype n = Size<N>(x);
  for (int k = 0; k < count; ++k) {
    const Real* yd = SerialData(Y[k]);
    Real* zd = SerialData(Z[k]);
    if (Y == Z) {
      for (sunindextype i = 0; i < n; ++i) zd[i] += a[k] * xd[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
    }
  }
  return 0;
}

template <int N>
int ScaleVectorArray(int count, Real* c, N_Vector* X, N_Vector* Z) {
  if (count < 1) return -1;
  if (count == 1) {
    Scale<N>(c[0], X[0], Z[0]);
    return 0;
  }
  const sunindextype n = Size<N>(Z[0]);
  for (int k = 0; k < count; ++k) {
    const Real* xd = SerialData(X[k]);
    Real* zd = SerialData(Z[k]);
    if (X == Z) {
      for (sunindextype i = 0; i < n; ++i) zd[i] *= c[k];
    } else {
      for (sunindextype i = 0; i < n; ++i) zd[i] = c[k] * xd[i];
    }
  }
  return 0;
}

template <int N>
void Install(N_Vector_Ops ops) {
  ops->nvlinearsum = LinearSum<N>;
  ops->nvconst = Const<N>;
  ops->nvprod = Prod<N>;
  ops->nvdiv = Div<N>;
  ops->nvscale = Scale<N>;
  ops->nvabs = Abs<N>;
  ops->nvinv = Inv<N>;
  ops->nvaddconst = AddConst<N>;
  ops->nvmaxnorm = MaxNorm<N>;
  ops->nvwrmsnorm = WrmsNorm<N>;
  ops->nvmin = Min<N>;
  ops->nvcompare = Compare<N>;
  ops->nvinvtest = InvTest<N>;
  ops->nvwsqrsumlocal = WSqrSumLocal<N>;
  ops->nvmaxnormlocal = MaxNorm<N>;
  ops->nvminlocal = Min<N>;
  ops->nvinvtestlocal = InvTest<N>;
  ops->nvlinearcombination = LinearCombination<N>;
  ops->nvscaleaddmulti = ScaleAddMulti<N>;
  ops->nvscalevectorarray = ScaleVectorArray<N>;
}

}  // namespace

void InstallCompiledSerialOps(N_Vector v) {
  // Every clone has the template's length.
  if (Length(v) == 4) {
    Install<4>(v->ops);
  } else {
    Install<0>(v->ops);
  }
}

}  // namespace passivearm

// SUNDIALS' generic entry points (N_VLinearSum(a, x, b, y, z) calls z->ops->nvlinearsum, and
// so on) are compiled into each of its libraries without optimisation, and the libraries call them
// through their procedure linkage tables. Defined here, in the program, the dynamic linker binds
// those calls to these definitions first: each does what the library's does (the same table
// entry, the same fallback where a fused operation is missing), without the unoptimised frame,
// and the plant's own linear sum is inlined. Where a library binds its calls locally, its own
// entry points run instead, with the same results.
using passivearm::LinearSum;
using passivearm::WrmsNorm;

void N_VLinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  if (z->ops->nvlinearsum == LinearSum<4>) return LinearSum<4>(a, x, b, y, z);
  z->ops->nvlinearsum(a, x, b, y, z);
}

void N_VConst(sunrealtype c, N_Vector z) { z->ops->nvconst(c, z); }

void N_VScale(sunrealtype c, N_Vector x, N_Vector z) { z->ops->nvscale(c, x, z); }

void N_VAbs(N_Vector x, N_Vector z) { z->ops->nvabs(x, z); }

void N_VInv(N_Vector x, N_Vector z) { z->ops->nvinv(x, z); }

void N_VAddConst(N_Vector x, sunrealtype b, N_Vector z) { z->ops->nvaddconst(x, b, z); }

sunrealtype N_VWrmsNorm(N_Vector x, N_Vector w) {
  if (x->ops->nvwrmsnorm == WrmsNorm<4>) return WrmsNorm<4>(x, w);
  return x->ops->nvwrmsnorm(x, w);
}

int N_VLinearCombination(int count, sunrealtype* c, N_Vector* X, N_Vector z) {
  if (z->ops->nvlinearcombination != nullptr) return z->ops->nvlinearcombination(count, c, X, z);
  z->ops->nvscale(c[0], X[0], z);
  for (int i = 1; i < count; ++i) z->ops->nvlinearsum(c[i], X[i], 1.0, z, z);
  return 0;
}

int N_VScaleAddMulti(int count, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (x->ops->nvscaleaddmulti != nullptr) return x->ops->nvscaleaddmulti(count, a, x, Y, Z);
  for (int i = 0; i < count; ++i) x->ops->nvlinearsum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

int N_VScaleVectorArray(int count, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  if (Z[0]->ops->nvscalevectorarray != nullptr)
    return Z[0]->ops->nvscalevectorarray(count, c, X, Z);
  for (int i = 0; i < count; ++i) Z[0]->ops->nvscale(c[i], X[i], Z[i]);
  return 0;
}
