#include "avoidlab/estimators/particle_bearing_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "avoidlab/estimators/vector_math.h"

// Each loop is compiled for AVX2 and for the x86-64 baseline (SSE2), the
// dynamic loader choosing by the CPU; elsewhere, once. Not under the
// thread sanitizer: its runtime is not up when the loader runs the clones'
// resolvers (a crash at start-up), and the bits are the same either way.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_THREAD__)
#define AVOIDLAB_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AVOIDLAB_VECTOR_CLONES
#endif

namespace avoidlab {
namespace {

AVOIDLAB_VECTOR_CLONES
void BearingTermsLoop(
    const double* __restrict x, const double* __restrict y,
    const double* __restrict z, std::size_t count, double uav_x, double uav_y,
    double uav_z, double cos_azimuth, double sin_azimuth, double cos_elevation,
    double sin_elevation, RangeDependentSigma sigma,
    double* __restrict azimuth_error, double* __restrict elevation_error,
    double* __restrict exponent, double* __restrict inverse_variance) {
  for (std::size_t i = 0; i < count; ++i) {
    const double dx = x[i] - uav_x;
    const double dy = y[i] - uav_y;
    const double dz = z[i] - uav_z;
    const double horizontal_squared = dx * dx + dy * dy;
    const double horizontal = std::sqrt(horizontal_squared);
    const double range = std::sqrt(horizontal_squared + dz * dz);
    // d turned by -z_theta about the vertical: its azimuth is theta_i -
    // z_theta (eq 6b); likewise in the vertical plane for eq 6c.
    const double e_theta =
        vector_math::Atan2(sin_azimuth * dx - cos_azimuth * dy,
                           cos_azimuth * dx + sin_azimuth * dy);
    const double e_phi =
        vector_math::Atan2(horizontal * sin_elevation - dz * cos_elevation,
                           horizontal * cos_elevation + dz * sin_elevation);
    const double r = range < sigma.min_range ? sigma.min_range : range;
    const double s = sigma.scale *
                     (1.0 - vector_math::Exp(r * sigma.log_delta));  // eq 16-17
    const double inverse = 1.0 / (s * s);
    azimuth_error[i] = e_theta;
    elevation_error[i] = e_phi;
    exponent[i] = -0.5 * (e_theta * e_theta + e_phi * e_phi) * inverse;
    inverse_variance[i] = inverse;
  }
}

// Sums over the particles: particle i goes to partial sum i mod kLanes, and
// the partial sums are added as (s0 + s1) + (s2 + s3), whatever the vector
// width. The partial sums are one vector of the compiler's vector extension
// (one AVX register, or two SSE2 ones); a last, partial block is padded
// with values that add nothing (weight 0).
constexpr std::size_t kLanes = 4;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

// Vectors cross no function boundary by value (their ABI depends on the
// target): the helpers take them by pointer and are inlined.
inline double Total(const Lanes& s) { return (s[0] + s[1]) + (s[2] + s[3]); }

// *v = p[0 .. width - 1], then `pad`.
inline void Load(Lanes* v, const double* p, std::size_t width, double pad) {
  if (width == kLanes) {
    std::memcpy(v, p, sizeof *v);
  } else {
    double padded[kLanes] = {pad, pad, pad, pad};
    for (std::size_t l = 0; l < width; ++l) padded[l] = p[l];
    std::memcpy(v, padded, sizeof *v);
  }
}

inline void Store(double* p, std::size_t width, const Lanes* v) {
  if (width == kLanes) {
    std::memcpy(p, v, sizeof *v);
  } else {
    for (std::size_t l = 0; l < width; ++l) p[l] = (*v)[l];
  }
}

inline std::size_t Width(std::size_t i, std::size_t count) {
  return count - i < kLanes ? count - i : kLanes;
}

// The weights and positions of particles i .. i + width - 1, padded with
// weight 0.
struct WeightedBlock {
  Lanes w, x, y, z;
};

inline void LoadBlock(WeightedBlock* b, const double* x, const double* y,
                      const double* z, const double* w, std::size_t i,
                      std::size_t width) {
  Load(&b->w, w + i, width, 0.0);
  Load(&b->x, x + i, width, 0.0);
  Load(&b->y, y + i, width, 0.0);
  Load(&b->z, z + i, width, 0.0);
}

// The loops' results, added up (Total) inside each loop's own clone.
struct SpreadSums {
  double aa, ae, ee, peak;
};
struct MomentSums {
  double x, y, z;
  double xx, xy, xz, yy, yz, zz;
};

AVOIDLAB_VECTOR_CLONES
SpreadSums SpreadLoop(const double* azimuth_error,
                      const double* elevation_error, const double* exponent,
                      const double* w, double nu_azimuth, double nu_elevation,
                      std::size_t count) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  Lanes aa{}, ae{}, ee{};
  Lanes peak = Lanes{} - kInfinity;
  for (std::size_t i = 0; i < count; i += kLanes) {
    const std::size_t width = Width(i, count);
    Lanes weight, a, e, q;
    Load(&weight, w + i, width, 0.0);
    Load(&a, azimuth_error + i, width, 0.0);
    Load(&e, elevation_error + i, width, 0.0);
    Load(&q, exponent + i, width, -kInfinity);
    // nu and e_i both lie in [-pi, pi]: one turn brings the difference
    // back into (-pi, pi].
    const Lanes raw = nu_azimuth - a;
    const Lanes above = raw - kTwoPi;
    const Lanes below = raw + kTwoPi;
    const Lanes da = raw > kPi ? above : (raw <= -kPi ? below : raw);
    const Lanes de = nu_elevation - e;
    const Lanes wa = weight * da;
    aa += wa * da;
    ae += wa * de;
    ee += weight * de * de;
    peak = q > peak ? q : peak;
  }
  return {Total(aa), Total(ae), Total(ee),
          std::max(std::max(peak[0], peak[1]), std::max(peak[2], peak[3]))};
}

AVOIDLAB_VECTOR_CLONES
void ScaleWeightsLoop(const double* __restrict exponent,
                      const double* __restrict inverse_variance, double shift,
                      std::size_t count, double* __restrict weights) {
  for (std::size_t i = 0; i < count; ++i) {
    weights[i] *= inverse_variance[i] * vector_math::Exp(exponent[i] - shift);
  }
}

AVOIDLAB_VECTOR_CLONES
double SumLoop(const double* w, std::size_t count) {
  Lanes sum{};
  for (std::size_t i = 0; i < count; i += kLanes) {
    Lanes v;
    Load(&v, w + i, Width(i, count), 0.0);
    sum += v;
  }
  return Total(sum);
}

AVOIDLAB_VECTOR_CLONES
double NormalizeLoop(double total, std::size_t count, double* weights) {
  Lanes squares{};
  for (std::size_t i = 0; i < count; i += kLanes) {
    const std::size_t width = Width(i, count);
    Lanes w;
    Load(&w, weights + i, width, 0.0);
    w /= total;
    Store(weights + i, width, &w);
    squares += w * w;
  }
  return Total(squares);
}

AVOIDLAB_VECTOR_CLONES
MomentSums MomentLoops(const double* x, const double* y, const double* z,
                       const double* w, std::size_t count) {
  Lanes mx{}, my{}, mz{};
  for (std::size_t i = 0; i < count; i += kLanes) {
    WeightedBlock b;
    LoadBlock(&b, x, y, z, w, i, Width(i, count));
    mx += b.w * b.x;
    my += b.w * b.y;
    mz += b.w * b.z;
  }
  MomentSums out{};
  out.x = Total(mx);
  out.y = Total(my);
  out.z = Total(mz);
  Lanes xx{}, xy{}, xz{}, yy{}, yz{}, zz{};
  for (std::size_t i = 0; i < count; i += kLanes) {
    WeightedBlock b;
    LoadBlock(&b, x, y, z, w, i, Width(i, count));
    const Lanes ex = b.x - out.x;
    const Lanes ey = b.y - out.y;
    const Lanes ez = b.z - out.z;
    const Lanes wx = b.w * ex;
    const Lanes wy = b.w * ey;
    const Lanes wz = b.w * ez;
    xx += wx * ex;
    xy += wx * ey;
    xz += wx * ez;
    yy += wy * ey;
    yz += wy * ez;
    zz += wz * ez;
  }
  out.xx = Total(xx);
  out.xy = Total(xy);
  out.xz = Total(xz);
  out.yy = Total(yy);
  out.yz = Total(yz);
  out.zz = Total(zz);
  return out;
}

AVOIDLAB_VECTOR_CLONES
void BoxMullerLoop(const double* __restrict uniforms, std::size_t count,
                   double* __restrict normals) {
  for (std::size_t k = 0; k < count; ++k) {
    const double radius = std::sqrt(-2.0 * vector_math::Log(uniforms[2 * k]));
    normals[k] = radius * vector_math::Cos2Pi(uniforms[2 * k + 1]);
  }
}

}  // namespace

void BearingLikelihoodTerms(const ParticleColumns& particles,
                            const Eigen::Vector3d& uav_position,
                            const Bearing& measured,
                            const RangeDependentSigma& sigma,
                            const BearingLikelihoodOutput& out) {
  BearingTermsLoop(particles.x, particles.y, particles.z, particles.count,
                   uav_position.x(), uav_position.y(), uav_position.z(),
                   std::cos(measured.azimuth), std::sin(measured.azimuth),
                   std::cos(measured.elevation), std::sin(measured.elevation),
                   sigma, out.azimuth_error, out.elevation_error, out.exponent,
                   out.inverse_variance);
}

BearingSpread SpreadOfBearings(const double* azimuth_error,
                               const double* elevation_error,
                               const double* exponent, const double* w,
                               const Eigen::Vector2d& nu, std::size_t count) {
  const SpreadSums sums = SpreadLoop(azimuth_error, elevation_error, exponent,
                                     w, nu(0), nu(1), count);
  BearingSpread out;
  out.spread << sums.aa, sums.ae, sums.ae, sums.ee;
  out.largest_exponent = sums.peak;
  return out;
}

double ScaleWeightsByLikelihood(const double* exponent,
                                const double* inverse_variance, double shift,
                                std::size_t count, double* weights) {
  ScaleWeightsLoop(exponent, inverse_variance, shift, count, weights);
  return SumLoop(weights, count);
}

double NormalizeWeights(double sum, std::size_t count, double* weights) {
  return NormalizeLoop(sum, count, weights);
}

void WeightedMoments(const ParticleColumns& particles, const double* w,
                     Eigen::Vector3d& mean, Eigen::Matrix3d& covariance) {
  const MomentSums m =
      MomentLoops(particles.x, particles.y, particles.z, w, particles.count);
  mean = {m.x, m.y, m.z};
  covariance << m.xx, m.xy, m.xz, m.xy, m.yy, m.yz, m.xz, m.yz, m.zz;
}

void BoxMullerNormals(const double* uniforms, std::size_t count,
                      double* normals) {
  BoxMullerLoop(uniforms, count, normals);
}

double KernelExp(double x) { return vector_math::Exp(x); }
double KernelLog(double x) { return vector_math::Log(x); }
double KernelCos2Pi(double u) { return vector_math::Cos2Pi(u); }
double KernelAtan2(double y, double x) { return vector_math::Atan2(y, x); }

}  // namespace avoidlab
