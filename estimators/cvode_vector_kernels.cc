#include "avoidlab/estimators/cvode_vector_kernels.h"

// Why these exist. They were written for the system SUNDIALS (Debian's
// 6.4.1, compiled without optimisation), where for a 9-vector the kernels
// were most of CVODE's per-step cost. With the optimised local build
// (scripts/build-sundials.sh, -O2) they still pay: SUNDIALS' serial kernels
// are general loops behind a special-case dispatch, these are unrolled for
// the two lengths used here. Measured with the -O2 build, one binary, the
// key on against off (docs/NOTES.md §6):
//   callgrind, `avoidlab mc --runs 20 --threads 1`: 2.86e9 against 3.71e9
//     instructions (-23 %);
//   one spherical EKF predict + update (BM_SphericalEkfStep/cvode): 28.4k
//     against 37.9k instructions (-25 %), 2.34 against 2.83 us CPU time;
//   `avoidlab mc --runs 300 --threads 1`: 3.95 against 4.58 s user time.
// The arithmetic is not bit-identical to SUNDIALS' own (which computes
// c (x + y) where these compute c x + c y, for one): without them every
// closed-loop result moves in its last bits, and the golden CVODE runs
// (tests/data/golden_runs) were recorded with them.
//
// The vector stays an ordinary serial vector (same content, same ID, so the
// dense linear solver accepts it); only the kernels in its ops table are
// replaced.

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace avoidlab {
namespace {

inline sunrealtype* Data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype Length(N_Vector v) { return NV_LENGTH_S(v); }

// Calls f(i) for i < n, with the two lengths used here (9: symmetric P,
// 12: full P) unrolled at compile time.
template <class F>
inline void ForEach(sunindextype n, F&& f) {
  if (n == 9) {
    for (int i = 0; i < 9; ++i) f(i);
  } else if (n == 12) {
    for (int i = 0; i < 12; ++i) f(i);
  } else {
    for (sunindextype i = 0; i < n; ++i) f(i);
  }
}

// Element-wise z_i = op(i): every output element is written after all
// inputs of that element are read, so outputs may alias inputs, as
// SUNDIALS allows.
template <class F>
inline void Assign(N_Vector z, F&& op) {
  sunrealtype* zd = Data(z);
  ForEach(Length(z), [&](sunindextype i) { zd[i] = op(i); });
}

template <class F>
inline sunrealtype Sum(N_Vector x, F&& term) {
  sunrealtype sum = 0.0;
  ForEach(Length(x), [&](sunindextype i) { sum += term(i); });
  return sum;
}

void FastLinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y,
                   N_Vector z) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  Assign(z, [&](sunindextype i) { return a * xd[i] + b * yd[i]; });
}
void FastConst(sunrealtype c, N_Vector z) {
  Assign(z, [&](sunindextype) { return c; });
}
void FastProd(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  Assign(z, [&](sunindextype i) { return xd[i] * yd[i]; });
}
void FastDiv(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  Assign(z, [&](sunindextype i) { return xd[i] / yd[i]; });
}
void FastScale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  Assign(z, [&](sunindextype i) { return c * xd[i]; });
}
void FastAbs(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  Assign(z, [&](sunindextype i) { return std::abs(xd[i]); });
}
void FastInv(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  Assign(z, [&](sunindextype i) { return 1.0 / xd[i]; });
}
void FastAddConst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype* xd = Data(x);
  Assign(z, [&](sunindextype i) { return xd[i] + b; });
}
void FastCompare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  Assign(z, [&](sunindextype i) { return std::abs(xd[i]) >= c ? 1.0 : 0.0; });
}
sunrealtype FastDotProd(N_Vector x, N_Vector y) {
  const sunrealtype *xd = Data(x), *yd = Data(y);
  return Sum(x, [&](sunindextype i) { return xd[i] * yd[i]; });
}
sunrealtype FastWSqrSum(N_Vector x, N_Vector w) {
  const sunrealtype *xd = Data(x), *wd = Data(w);
  return Sum(x, [&](sunindextype i) {
    const sunrealtype p = xd[i] * wd[i];
    return p * p;
  });
}
sunrealtype FastWSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  const sunrealtype *xd = Data(x), *wd = Data(w), *idd = Data(id);
  return Sum(x, [&](sunindextype i) {
    const sunrealtype p = idd[i] > 0.0 ? xd[i] * wd[i] : 0.0;
    return p * p;
  });
}
sunrealtype FastWrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(FastWSqrSum(x, w) / static_cast<sunrealtype>(Length(x)));
}
sunrealtype FastWrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(FastWSqrSumMask(x, w, id) /
                   static_cast<sunrealtype>(Length(x)));
}
sunrealtype FastWL2Norm(N_Vector x, N_Vector w) {
  return std::sqrt(FastWSqrSum(x, w));
}
sunrealtype FastL1Norm(N_Vector x) {
  const sunrealtype* xd = Data(x);
  return Sum(x, [&](sunindextype i) { return std::abs(xd[i]); });
}
sunrealtype FastMaxNorm(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype m = 0.0;
  ForEach(Length(x), [&](sunindextype i) { m = std::max(m, std::abs(xd[i])); });
  return m;
}
sunrealtype FastMin(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype m = xd[0];
  ForEach(Length(x), [&](sunindextype i) { m = std::min(m, xd[i]); });
  return m;
}
sunbooleantype FastInvTest(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  sunbooleantype ok = SUNTRUE;
  ForEach(Length(z), [&](sunindextype i) {
    if (xd[i] == 0.0) {
      ok = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  });
  return ok;
}
int FastLinearCombination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  Assign(z, [&](sunindextype i) {
    sunrealtype sum = 0.0;
    for (int j = 0; j < nvec; ++j) sum += c[j] * Data(X[j])[i];
    return sum;
  });
  return 0;
}
int FastScaleAddMulti(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y,
                      N_Vector* Z) {
  for (int j = 0; j < nvec; ++j) FastLinearSum(a[j], x, 1.0, Y[j], Z[j]);
  return 0;
}
int FastDotProdMulti(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) {
  for (int j = 0; j < nvec; ++j) d[j] = FastDotProd(x, Y[j]);
  return 0;
}
int FastLinearSumVectorArray(int nvec, sunrealtype a, N_Vector* X,
                             sunrealtype b, N_Vector* Y, N_Vector* Z) {
  for (int j = 0; j < nvec; ++j) FastLinearSum(a, X[j], b, Y[j], Z[j]);
  return 0;
}
int FastScaleVectorArray(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  for (int j = 0; j < nvec; ++j) FastScale(c[j], X[j], Z[j]);
  return 0;
}
int FastConstVectorArray(int nvec, sunrealtype c, N_Vector* Z) {
  for (int j = 0; j < nvec; ++j) FastConst(c, Z[j]);
  return 0;
}
int FastWrmsNormVectorArray(int nvec, N_Vector* X, N_Vector* W,
                            sunrealtype* m) {
  for (int j = 0; j < nvec; ++j) m[j] = FastWrmsNorm(X[j], W[j]);
  return 0;
}
int FastScaleAddMultiVectorArray(int nvec, int nsum, sunrealtype* a,
                                 N_Vector* X, N_Vector** Y, N_Vector** Z) {
  for (int k = 0; k < nvec; ++k) {
    for (int j = 0; j < nsum; ++j) {
      FastLinearSum(a[j], X[k], 1.0, Y[j][k], Z[j][k]);
    }
  }
  return 0;
}
int FastLinearCombinationVectorArray(int nvec, int nsum, sunrealtype* c,
                                     N_Vector** X, N_Vector* Z) {
  for (int k = 0; k < nvec; ++k) {
    Assign(Z[k], [&](sunindextype i) {
      sunrealtype sum = 0.0;
      for (int j = 0; j < nsum; ++j) sum += c[j] * Data(X[j][k])[i];
      return sum;
    });
  }
  return 0;
}

}  // namespace

void UseFastVectorKernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = FastLinearSum;
  ops->nvconst = FastConst;
  ops->nvprod = FastProd;
  ops->nvdiv = FastDiv;
  ops->nvscale = FastScale;
  ops->nvabs = FastAbs;
  ops->nvinv = FastInv;
  ops->nvaddconst = FastAddConst;
  ops->nvdotprod = FastDotProd;
  ops->nvmaxnorm = FastMaxNorm;
  ops->nvwrmsnorm = FastWrmsNorm;
  ops->nvwrmsnormmask = FastWrmsNormMask;
  ops->nvmin = FastMin;
  ops->nvwl2norm = FastWL2Norm;
  ops->nvl1norm = FastL1Norm;
  ops->nvcompare = FastCompare;
  ops->nvinvtest = FastInvTest;
  ops->nvlinearcombination = FastLinearCombination;
  ops->nvscaleaddmulti = FastScaleAddMulti;
  ops->nvdotprodmulti = FastDotProdMulti;
  ops->nvlinearsumvectorarray = FastLinearSumVectorArray;
  ops->nvscalevectorarray = FastScaleVectorArray;
  ops->nvconstvectorarray = FastConstVectorArray;
  ops->nvwrmsnormvectorarray = FastWrmsNormVectorArray;
  ops->nvwrmsnormmaskvectorarray = nullptr;  // generic fallback
  ops->nvscaleaddmultivectorarray = FastScaleAddMultiVectorArray;
  ops->nvlinearcombinationvectorarray = FastLinearCombinationVectorArray;
  ops->nvdotprodlocal = FastDotProd;
  ops->nvmaxnormlocal = FastMaxNorm;
  ops->nvminlocal = FastMin;
  ops->nvl1normlocal = FastL1Norm;
  ops->nvinvtestlocal = FastInvTest;
  ops->nvwsqrsumlocal = FastWSqrSum;
  ops->nvwsqrsummasklocal = FastWSqrSumMask;
}
}  // namespace avoidlab
