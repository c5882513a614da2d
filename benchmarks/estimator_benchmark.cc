// (b) One spherical-EKF predict (eq 22-23) + update (eq 24-26) per 0.02 s
// step with each propagator, along the straight 10 s pre-run with noisy
// bearings, and the same for the inverse-depth and iterated EKFs, the
// Cartesian EKF, the three UKFs (their sigma points go through RK4 with
// estimator.rk4_substeps, whatever the propagator), the
// range-parameterised bank at its default size (restarted, so spread
// again, every 500 steps) and the particle filter (its default N, and
// N = 250 and 4000: the cost is linear in N), and the moving-state filters
// on the same flight (the object's velocity 0 to them is one more state):
// cv_ekf, cv_ukf, rp_cv_ekf, msc_ekf, cv_particle_filter (its default N and the
// benchmark studies' 10 000); the median of 5 repetitions is the reported
// figure; and the batch smoother with its defaults (a solve every 10th
// step). (e) The particle filter's floors (below).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "avoidlab/estimators/batch_smoother.h"
#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/cv_ekf.h"
#include "avoidlab/estimators/cv_particle_filter.h"
#include "avoidlab/estimators/cv_ukf.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/msc_ekf.h"
#include "avoidlab/estimators/particle_bearing_kernel.h"
#include "avoidlab/estimators/particle_filter.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/estimators/unscented_kf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/random_streams.h"
#include "benchmarks/benchmark_budget.h"
#include "benchmarks/benchmark_scenarios.h"

namespace avoidlab::bench {
namespace {

struct Flight {
  UavState start;
  Bearing first;
  double range_guess = 0.0;
  std::vector<UavMotion> motions;     // interval k
  std::vector<UavState> next;         // UAV at the end of interval k
  std::vector<Bearing> measurements;  // bearing at the end of interval k
};

const Flight& PrerunFlight() {
  static const Flight flight = [] {
    Flight f;
    const Eigen::Vector3d object(400.0, 30.0, -20.0);
    const double w_v = EstimatorOptions().width_of_view_rad();
    std::mt19937 rng(20120302);
    std::normal_distribution<double> normal(0.0, 1.0);
    auto measure = [&](const UavState& u) {
      const Eigen::Vector3d rel = object - u.position;
      const double sigma = BearingNoiseSigma(rel.norm(), 20.0, 0.99, w_v);
      const Eigen::Vector2d b = BearingOf<double>(rel);
      return Bearing{b(0) + sigma * normal(rng), b(1) + sigma * normal(rng)};
    };
    f.start.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
    f.first = measure(f.start);
    f.range_guess = 1.3 * object.norm();
    UavState uav = f.start;
    for (int k = 0; k < 500; ++k) {
      f.motions.push_back({uav, Eigen::Vector3d::Zero(), kDt});
      uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
      f.next.push_back(uav);
      f.measurements.push_back(measure(uav));
    }
    return f;
  }();
  return flight;
}

// The registered estimator `name`, stepped through its class Ekf (final:
// the calls are direct, as in a study).
template <class Ekf>
void EkfStep(benchmark::State& state, std::string_view name,
             PropagatorKind kind, bool fast_vector_kernels = true,
             EstimatorOptions options = {}) {
  const Flight& f = PrerunFlight();
  options.propagator = kind;
  options.cvode.fast_vector_kernels = fast_vector_kernels;
  const std::unique_ptr<Estimator> made = MakeEstimator(name, options);
  Ekf& ekf = dynamic_cast<Ekf&>(*made);
  std::size_t k = 0;
  auto restart = [&] {
    if (!ekf.Initialize(f.start, f.first, f.range_guess).ok()) {
      state.SkipWithError("initialize failed");
    }
    k = 0;
  };
  restart();
  for (auto _ : state) {
    Status s = ekf.Predict(f.motions[k]);
    if (s.ok()) s = ekf.Update(f.next[k], f.measurements[k]);
    if (!s.ok()) {
      state.SkipWithError(s.reason().c_str());
      break;
    }
    benchmark::DoNotOptimize(ekf);
    if (++k == f.motions.size()) restart();  // 1 in 500 steps
  }
}

void BM_SphericalEkfStep(benchmark::State& state, PropagatorKind kind,
                         bool fast_vector_kernels = true) {
  EkfStep<SphericalEkf>(state, "spherical_ekf", kind, fast_vector_kernels);
}
void BM_InverseDepthEkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<InverseDepthEkf>(state, "inverse_depth_ekf", kind);
}
void BM_IteratedEkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<IteratedEkf>(state, "iterated_ekf", kind);
}

void BM_CartesianEkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<CartesianEkf>(state, "cartesian_ekf", kind);
}
void BM_SphericalUkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<SphericalUkf>(state, "ukf_spherical", kind);
}
void BM_InverseDepthUkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<InverseDepthUkf>(state, "ukf_inverse_depth", kind);
}
void BM_CartesianUkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<CartesianUkf>(state, "ukf_cartesian", kind);
}
void BM_RangeParameterisedEkfStep(benchmark::State& state,
                                  PropagatorKind kind) {
  EkfStep<RangeParameterisedEkf>(state, "rp_ekf", kind);
}

// N particles; 0: the default of [estimator.particle_filter].
void BM_ParticleFilterStep(benchmark::State& state, int particles) {
  EstimatorOptions options;
  if (particles > 0) {
    options.Section<ParticleFilterOptions>().particles = particles;
  }
  EkfStep<ParticleFilter>(state, "particle_filter", PropagatorKind::kRk4, true,
                          std::move(options));
}

// Its defaults: a Ceres solve every cadence-th step over the window and the
// bins of older bearings; the first solve after each restart starts from
// the candidates of InitialGuess.
void BM_BatchSmootherStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<BatchSmoother>(state, "batch_smoother", kind);
}

void BM_CvEkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<CvEkf>(state, "cv_ekf", kind);
}
void BM_CvUkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<CvUkf>(state, "cv_ukf", kind);
}
void BM_RangeParameterisedCvEkfStep(benchmark::State& state,
                                    PropagatorKind kind) {
  EkfStep<RangeParameterisedCvEkf>(state, "rp_cv_ekf", kind);
}
void BM_MscEkfStep(benchmark::State& state, PropagatorKind kind) {
  EkfStep<MscEkf>(state, "msc_ekf", kind);
}
void BM_CvParticleFilterStep(benchmark::State& state, int particles) {
  EstimatorOptions options;
  if (particles > 0) {
    options.Section<ParticleFilterOptions>().particles = particles;
  }
  EkfStep<CvParticleFilter>(state, "cv_particle_filter", PropagatorKind::kRk4,
                            true, std::move(options));
}

// The floors of the particle filter's step (docs/performance.md, The
// particle filter's update): its cloud after 250 steps of the pre-run (the
// UAV there, the next bearing), and on it the per-particle bearing
// likelihood terms in the vectorised kernel (particle_bearing_kernel.h) and
// the same terms with <cmath> (BearingModel's bearing, the filter's exp
// form of eq 16-17, as the filter computed them before the kernel); and
// the 3000 normals of one resampling's roughening, one by one with <cmath>
// (StepDraws::Normal) and in the kernel.
constexpr std::size_t kParticles = 1000;
constexpr int kCloudStep = 250;

struct Cloud {
  Cloud() : x(kParticles), y(kParticles), z(kParticles) {
    const Flight& f = PrerunFlight();
    const std::unique_ptr<Estimator> made =
        MakeEstimator("particle_filter", EstimatorOptions());
    auto& pf = dynamic_cast<ParticleFilter&>(*made);
    bool ok = pf.Initialize(f.start, f.first, f.range_guess).ok();
    for (int k = 0; ok && k < kCloudStep; ++k) {
      ok = pf.Predict(f.motions[k]).ok() &&
           pf.Update(f.next[k], f.measurements[k]).ok();
    }
    const std::vector<Eigen::Vector3d> p = pf.particles();
    for (std::size_t i = 0; i < kParticles; ++i) {
      x[i] = p[i].x();
      y[i] = p[i].y();
      z[i] = p[i].z();
    }
    uav = f.next[kCloudStep].position;
    measured = f.measurements[kCloudStep];
    const EstimatorOptions o;
    m0 = o.m0;
    delta = o.delta;
    width_of_view = o.width_of_view_rad();
    min_range = o.min_range;
  }
  std::vector<double> x, y, z;
  Eigen::Vector3d uav;
  Bearing measured;
  double m0, delta, width_of_view, min_range;
};

void BM_ParticleFloor_kernel_likelihood(benchmark::State& state) {
  const Cloud cloud;
  std::vector<double> a(kParticles), e(kParticles), q(kParticles),
      g(kParticles);
  const RangeDependentSigma sigma{cloud.m0 * cloud.width_of_view / 300.0,
                                  std::log(cloud.delta), cloud.min_range};
  for (auto _ : state) {
    BearingLikelihoodTerms(
        {cloud.x.data(), cloud.y.data(), cloud.z.data(), kParticles}, cloud.uav,
        cloud.measured, sigma, {a.data(), e.data(), q.data(), g.data()});
    benchmark::DoNotOptimize(q.data());
    benchmark::ClobberMemory();
  }
}

void BM_ParticleFloor_cmath_likelihood(benchmark::State& state) {
  const Cloud cloud;
  const BearingModel model =
      BearingModel::RangeDependent(cloud.m0, cloud.delta, cloud.width_of_view);
  const double scale = cloud.m0 * cloud.width_of_view / 300.0;
  const double log_delta = std::log(cloud.delta);
  std::vector<double> log_w(kParticles);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kParticles; ++i) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(cloud.x[i], cloud.y[i], cloud.z[i]) - cloud.uav;
      const Eigen::Vector2d e =
          BearingModel::Innovation(cloud.measured, model.Predict(d));
      // eq 16-17 in the filter's form, delta^r = exp(r ln delta).
      const double s =
          scale *
          (1.0 - std::exp(std::max(d.norm(), cloud.min_range) * log_delta));
      log_w[i] = -0.5 * e.squaredNorm() / (s * s) - 2.0 * std::log(s);
    }
    benchmark::DoNotOptimize(log_w.data());
    benchmark::ClobberMemory();
  }
}

void BM_ParticleFloor_cmath_normals(benchmark::State& state) {
  const RandomStreams streams(1, 2);
  std::uint64_t event = 0;
  std::vector<double> normals(3 * kParticles);
  for (auto _ : state) {
    const StepDraws draws = streams.Step(Stream::kEstimator, 0, event++);
    for (std::size_t k = 0; k < normals.size(); ++k) {
      normals[k] = draws.Normal(1 + k);
    }
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
  }
}

void BM_ParticleFloor_kernel_normals(benchmark::State& state) {
  const RandomStreams streams(1, 2);
  std::uint64_t event = 0;
  std::vector<double> uniforms(6 * kParticles), normals(3 * kParticles);
  for (auto _ : state) {
    const StepDraws draws = streams.Step(Stream::kEstimator, 0, event++);
    draws.Uniforms(2, uniforms.size(), uniforms.data());
    BoxMullerNormals(uniforms.data(), normals.size(), normals.data());
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_ParticleFloor_kernel_likelihood)->Apply(Budget5x200ms);
BENCHMARK(BM_ParticleFloor_cmath_likelihood)->Apply(Budget5x200ms);
BENCHMARK(BM_ParticleFloor_cmath_normals)->Apply(Budget5x200ms);
BENCHMARK(BM_ParticleFloor_kernel_normals)->Apply(Budget5x200ms);

#define AVOIDLAB_EKF_STEP(function, label, ...) \
  BENCHMARK_CAPTURE(function, label, __VA_ARGS__)->Apply(Budget5x200ms)

AVOIDLAB_EKF_STEP(BM_SphericalEkfStep, rk4, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_SphericalEkfStep, cvode, PropagatorKind::kCvode);
// CVODE on SUNDIALS' own serial vector kernels (cvode_vector_kernels.cc).
AVOIDLAB_EKF_STEP(BM_SphericalEkfStep, cvode_serial_vector_kernels,
                  PropagatorKind::kCvode, false);
AVOIDLAB_EKF_STEP(BM_SphericalEkfStep, discrete, PropagatorKind::kDiscrete);
AVOIDLAB_EKF_STEP(BM_InverseDepthEkfStep, rk4, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_InverseDepthEkfStep, cvode, PropagatorKind::kCvode);
AVOIDLAB_EKF_STEP(BM_InverseDepthEkfStep, discrete, PropagatorKind::kDiscrete);
AVOIDLAB_EKF_STEP(BM_IteratedEkfStep, rk4, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_IteratedEkfStep, cvode, PropagatorKind::kCvode);
// The propagator option does not apply to these: one row each.
AVOIDLAB_EKF_STEP(BM_CartesianEkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_SphericalUkfStep, sigma_rk4, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_InverseDepthUkfStep, sigma_rk4, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_CartesianUkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_RangeParameterisedEkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_ParticleFilterStep, default_particles, 0);
AVOIDLAB_EKF_STEP(BM_ParticleFilterStep, particles_250, 250);
AVOIDLAB_EKF_STEP(BM_ParticleFilterStep, particles_4000, 4000);
AVOIDLAB_EKF_STEP(BM_BatchSmootherStep, defaults, PropagatorKind::kRk4);
// The motion model is exact: the propagator option does not apply.
AVOIDLAB_EKF_STEP(BM_CvEkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_CvUkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_RangeParameterisedCvEkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_MscEkfStep, exact, PropagatorKind::kRk4);
AVOIDLAB_EKF_STEP(BM_CvParticleFilterStep, default_particles, 0);
AVOIDLAB_EKF_STEP(BM_CvParticleFilterStep, particles_10000, 10000);

}  // namespace
}  // namespace avoidlab::bench
