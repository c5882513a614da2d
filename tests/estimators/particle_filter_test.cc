// The particle filter (docs/estimators.md, Particle filter): options, the
// initial draw (eq 19 range prior, eq 28 angles), its own random stream,
// resampling and roughening, re-initialisation, the wrapped azimuth, and
// convergence of the mean and covariance to the batch posterior as N grows.

#include "avoidlab/estimators/particle_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using namespace testing_support;

EstimatorOptions WithParticles(int n, EstimatorRandomKey key = {}) {
  EstimatorOptions options;
  options.Section<ParticleFilterOptions>().particles = n;
  options.random_key = key;
  return options;
}

// Made through the registry, as a track bank makes it.
std::unique_ptr<ParticleFilter> MakeParticleFilter(
    const EstimatorOptions& options) {
  std::unique_ptr<Estimator> e = MakeEstimator("particle_filter", options);
  if (!dynamic_cast<ParticleFilter*>(e.get())) return nullptr;
  return std::unique_ptr<ParticleFilter>(
      static_cast<ParticleFilter*>(e.release()));
}

// Mean and standard deviation of N(mean, sd^2) truncated below at `floor`.
std::pair<double, double> TruncatedNormal(double mean, double sd,
                                          double floor) {
  const double a = (floor - mean) / sd;
  const double density =
      std::exp(-0.5 * a * a) / std::sqrt(2.0 * std::numbers::pi);
  const double lambda = density / (0.5 * std::erfc(a / std::sqrt(2.0)));
  return {mean + sd * lambda,
          sd * std::sqrt(1.0 + a * lambda - lambda * lambda)};
}

// ---------------------------------------------------------------- options

TEST(ParticleFilterOptionsTest, DefaultsAreValidAndDescribed) {
  EXPECT_TRUE(ParticleFilterOptions().Validate().ok());
  ParticleFilterOptions options;
  FieldCollector c;
  options.DescribeFields(c);
  EXPECT_EQ(c.all, (std::set<std::string>{"particles", "resample_ess",
                                          "bandwidth_scale"}));
  EXPECT_EQ(c.tunable,
            (std::set<std::string>{"resample_ess", "bandwidth_scale"}));
}

TEST(ParticleFilterOptionsTest, OutOfRangeValuesNameTheKey) {
  struct Case {
    void (*set)(ParticleFilterOptions&);
    const char* key;
  };
  const Case cases[] = {
      {[](ParticleFilterOptions& o) { o.particles = 8; },
       "estimator.particle_filter.particles"},
      {[](ParticleFilterOptions& o) { o.resample_ess = 0.0; },
       "estimator.particle_filter.resample_ess"},
      {[](ParticleFilterOptions& o) { o.resample_ess = 1.5; },
       "estimator.particle_filter.resample_ess"},
      {[](ParticleFilterOptions& o) { o.bandwidth_scale = -0.1; },
       "estimator.particle_filter.bandwidth_scale"},
  };
  for (const Case& c : cases) {
    EstimatorOptions all;
    c.set(all.Section<ParticleFilterOptions>());
    const Status s = all.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_TRUE(Contains(s.reason(), c.key));
  }
}

// The random key is not a config field: it is neither described nor
// validated, and a config's options carry the zero key.
TEST(ParticleFilterOptionsTest, TheRandomKeyIsNoConfigField) {
  EstimatorOptions options;
  options.random_key = {7, 8, 9};
  const std::vector<std::string> names =
      DirectFieldNames([&](FieldVisitor& v) { options.DescribeFields(v); });
  for (const std::string& name : names) {
    EXPECT_EQ(name.find("random"), std::string::npos) << name;
  }
  EXPECT_EQ(EstimatorOptions().random_key.seed, 0u);
}

TEST(ParticleFilterTest, MemoryIsTheParticlesBytes) {
  const EstimatorRegistration* r = FindEstimator("particle_filter");
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(r->memory);
  EstimatorOptions options = WithParticles(4000);
  const TrackMemory m = r->memory(options.sections.Only(r->sections));
  // What the registration tells the preflight is what the track holds.
  EXPECT_EQ(m.fixed_bytes, MakeParticleFilter(options)->allocated_bytes());
  EXPECT_EQ(m.fixed_bytes, 168.0 * 4000);
  EXPECT_EQ(m.bytes_per_bearing, 0.0);
  EXPECT_TRUE(Contains(m.setting, "estimator.particle_filter.particles"));
}

// ------------------------------------------------------------ the draw

// Initialize: angles N(first, sigma(g)^2) (eq 28 at the range guess),
// range N(g, a1 (e_r_fraction g)^2) (eq 19) redrawn below 0.1 g; the
// particles are uav + r u(theta, phi) (eq 7) with equal weights.
TEST(ParticleFilterTest, InitialDrawFollowsThePriors) {
  const int n = 20000;
  EstimatorOptions options = WithParticles(n);
  auto pf = MakeParticleFilter(options);
  ASSERT_NE(pf, nullptr);
  UavState uav = StraightStart();
  uav.position = Eigen::Vector3d(10.0, -20.0, 5.0);
  const Bearing first{2.8, 0.2};
  const double g = 400.0;
  ASSERT_TRUE(pf->Initialize(uav, first, g).ok());
  ASSERT_EQ(pf->particle_count(), n);
  EXPECT_EQ(pf->effective_sample_size(), n);
  const double sigma =
      BearingNoiseSigma(g, options.m0, options.delta, kWidthOfViewRad);
  double sum_r = 0, sum_rr = 0, sum_t = 0, sum_tt = 0, sum_p = 0, min_r = g;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(pf->weights()[static_cast<std::size_t>(i)], 1.0 / n);
    const Eigen::Vector3d s = CartesianToSpherical<double>(
        Eigen::Vector3d(pf->particle(i) - uav.position));
    const double dt = WrapAngle(s(1) - first.azimuth);
    sum_r += s(0);
    sum_rr += s(0) * s(0);
    sum_t += dt;
    sum_tt += dt * dt;
    sum_p += s(2) - first.elevation;
    min_r = std::min(min_r, s(0));
  }
  const double mean_r = sum_r / n;
  const double sd_r = std::sqrt(sum_rr / n - mean_r * mean_r);
  const double sd_t = std::sqrt(sum_tt / n - (sum_t / n) * (sum_t / n));
  // The truncation at 0.1 g (z = -1.8) raises the mean by 0.08 sigma_r and
  // narrows the spread by 8 %.
  const double sigma_r = 0.5 * g;
  const auto [truncated_mean, truncated_sd] =
      TruncatedNormal(g, sigma_r, 0.1 * g);
  EXPECT_NEAR(mean_r, truncated_mean, 0.02 * sigma_r);
  EXPECT_NEAR(sd_r, truncated_sd, 0.02 * sigma_r);
  EXPECT_GE(min_r, 0.1 * g * (1 - 1e-12));
  EXPECT_NEAR(sum_t / n, 0.0, 0.03 * sigma);
  EXPECT_NEAR(sd_t, sigma, 0.03 * sigma);
  EXPECT_NEAR(sum_p / n, 0.0, 0.03 * sigma);
  EXPECT_TRUE(IsSpd(pf->InertialCovariance(uav)));
  EXPECT_FALSE(pf->LastInnovation().valid);
  // The bandwidth of the Gaussian kernel in d = 3 dimensions.
  EXPECT_DOUBLE_EQ(pf->bandwidth(), std::pow(4.0 / (5.0 * n), 1.0 / 7.0));
}

// The draws are a function of the key and the filter's own history only:
// the same key gives the same particles bit for bit, another seed, run or
// object other particles.
TEST(ParticleFilterTest, DrawsDependOnTheKeyOnly) {
  const UavState uav = StraightStart();
  auto particles = [&](EstimatorRandomKey key) {
    auto pf = MakeParticleFilter(WithParticles(64, key));
    EXPECT_TRUE(pf->Initialize(uav, {0.1, 0.0}, 300.0).ok());
    return pf->particles();
  };
  const auto base = particles({1, 2, 0});
  EXPECT_EQ(particles({1, 2, 0}), base);
  EXPECT_NE(particles({2, 2, 0}), base);
  EXPECT_NE(particles({1, 3, 0}), base);
  EXPECT_NE(particles({1, 2, 1}), base);
}

// ------------------------------------------------------ update, resampling

// With resample_ess = 1 every update resamples; the copies are roughened
// (no two particles coincide) and the weights are equal again. With
// bandwidth_scale = 0 the copies stay duplicates.
TEST(ParticleFilterTest, ResamplingRoughensTheCopies) {
  for (double scale : {1.0, 0.0}) {
    EstimatorOptions options = WithParticles(500);
    options.Section<ParticleFilterOptions>().resample_ess = 1.0;
    options.Section<ParticleFilterOptions>().bandwidth_scale = scale;
    auto pf = MakeParticleFilter(options);
    UavState uav = StraightStart();
    const Eigen::Vector3d object(300.0, 40.0, -10.0);
    ASSERT_TRUE(pf->Initialize(uav, TrueBearing(object, uav), 350.0).ok());
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(pf->Predict({uav, Eigen::Vector3d::Zero(), kDt}).ok());
      uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
      const Status s = pf->Update(uav, TrueBearing(object, uav));
      if (scale == 0.0 && !s.ok()) break;  // a collapsed cloud may fail
      ASSERT_TRUE(s.ok()) << s.reason();
      EXPECT_EQ(pf->resamplings(), k + 1);
      EXPECT_EQ(pf->weights().front(), 1.0 / 500);
    }
    std::set<std::array<double, 3>> distinct;
    for (const Eigen::Vector3d& x : pf->particles()) {
      distinct.insert({x.x(), x.y(), x.z()});
    }
    if (scale > 0.0) {
      EXPECT_EQ(distinct.size(), 500u);
    } else {
      EXPECT_LT(distinct.size(), 500u);
    }
  }
}

// A weighted update: the weights are the normalised likelihoods, the ESS is
// 1 / sum w^2, the innovation is taken at the mean before the update and S
// is the weighted spread of the particles' bearings plus R_k at the mean.
TEST(ParticleFilterTest, UpdateWeightsByTheLikelihood) {
  EstimatorOptions options = WithParticles(400);
  options.Section<ParticleFilterOptions>().resample_ess = 1e-9;  // never
  auto pf = MakeParticleFilter(options);
  UavState uav = StraightStart();
  ASSERT_TRUE(pf->Initialize(uav, {0.3, -0.05}, 250.0).ok());
  ASSERT_TRUE(pf->Predict({uav, Eigen::Vector3d::Zero(), kDt}).ok());
  uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
  const std::vector<Eigen::Vector3d> x = pf->particles();
  const Eigen::Vector3d mean_before = pf->InertialPosition(uav);
  const Bearing z{0.33, -0.04};
  ASSERT_TRUE(pf->Update(uav, z).ok());
  std::vector<double> w(x.size());
  double sum = 0.0;
  Eigen::Vector2d h_mean =
      BearingOf<double>(Eigen::Vector3d(mean_before - uav.position));
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d d = x[i] - uav.position;
    const Eigen::Vector2d h = BearingOf<double>(d);
    const double sigma =
        BearingNoiseSigma(d.norm(), options.m0, options.delta, kWidthOfViewRad);
    const Eigen::Vector2d e(WrapAngle(z.azimuth - h(0)), z.elevation - h(1));
    w[i] = std::exp(-0.5 * e.squaredNorm() / (sigma * sigma)) / (sigma * sigma);
    sum += w[i];
    const Eigen::Vector2d dh(WrapAngle(h(0) - h_mean(0)), h(1) - h_mean(1));
    spread += dh * dh.transpose() / static_cast<double>(x.size());
  }
  double sum_squares = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    w[i] /= sum;
    EXPECT_NEAR(pf->weights()[i], w[i], 1e-12 + 1e-9 * w[i]);
    sum_squares += w[i] * w[i];
    mean += w[i] * x[i];
  }
  EXPECT_NEAR(pf->effective_sample_size(), 1.0 / sum_squares,
              1e-9 / sum_squares);
  EXPECT_LT((pf->InertialPosition(uav) - mean).norm(), 1e-9 * mean.norm());
  const Innovation& in = pf->LastInnovation();
  EXPECT_TRUE(in.applied);
  EXPECT_NEAR(in.nu(0), z.azimuth - h_mean(0), 1e-12);
  EXPECT_NEAR(in.nu(1), z.elevation - h_mean(1), 1e-12);
  const double r = (mean_before - uav.position).norm();
  const double sigma =
      BearingNoiseSigma(r, options.m0, options.delta, kWidthOfViewRad);
  const Eigen::Matrix2d S =
      spread + Eigen::Matrix2d::Identity() * sigma * sigma;
  EXPECT_LT((in.S - S).norm(), 1e-9 * S.norm());
}

// The same noisy flight in a scene turned by pi about the vertical (every
// azimuth across the +-pi cut, the same noise) gives the turned estimate:
// the azimuth differences of the likelihood and the innovation are
// wrapped. The draws are relative to the first bearing, so both clouds are
// the same up to rounding; without resampling (the roughening's Cholesky
// factor is not turned with the scene) the weights are too.
TEST(ParticleFilterTest, AzimuthAcrossThePiCut) {
  const Eigen::Vector3d object(300.0, 8.0, -15.0);
  auto fly = [&](double turn) {
    const Eigen::Matrix3d Rz =
        Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::mt19937 rng(5);
    std::normal_distribution<double> normal;
    EstimatorOptions options = WithParticles(1000);
    options.Section<ParticleFilterOptions>().resample_ess = 1e-9;  // never
    auto pf = MakeParticleFilter(options);
    UavState uav = StraightStart();
    uav.velocity = Rz * uav.velocity;
    const Eigen::Vector3d o = Rz * object;
    const Eigen::Vector3d a = Rz * Eigen::Vector3d(0.0, 3.0, 0.0);
    auto measure = [&] { return NoisyBearing(o - uav.position, normal, rng); };
    EXPECT_TRUE(pf->Initialize(uav, measure(), 360.0).ok());
    for (int k = 0; k < 100; ++k) {
      EXPECT_TRUE(pf->Predict({uav, a, kDt}).ok());
      uav = PropagateUav(uav, a, kDt);
      EXPECT_TRUE(pf->Update(uav, measure()).ok());
    }
    EXPECT_LT(pf->effective_sample_size(), 500.0);
    return Eigen::Vector3d(Rz.transpose() * pf->InertialPosition(uav));
  };
  const Eigen::Vector3d straight = fly(0.0);
  const Eigen::Vector3d turned = fly(std::numbers::pi);
  EXPECT_LT((turned - straight).norm(), 1e-6 * straight.norm())
      << straight.transpose() << " vs " << turned.transpose();
}

// ------------------------------------------------------- re-initialisation

// Step 6: a new draw (distinct from the first: the draw counter moved on)
// around the point with the e_R of Initialize, translated onto the point.
TEST(ParticleFilterTest, ReinitializationDrawsAroundThePoint) {
  auto pf = MakeParticleFilter(WithParticles(4000));
  UavState uav = StraightStart();
  ASSERT_TRUE(pf->Initialize(uav, {0.0, 0.0}, 400.0).ok());
  const std::vector<Eigen::Vector3d> first = pf->particles();
  const Eigen::Vector3d point(250.0, 30.0, -20.0);
  ASSERT_TRUE(pf->Reinitialize(uav, point).ok());
  EXPECT_LT((pf->InertialPosition(uav) - point).norm(), 1e-9 * point.norm());
  // The range spread is e_R of Initialize (0.5 x 400 m), not of the point
  // (0.5 x 254 m), truncated at 0.1 x 254 m.
  const Eigen::Vector3d u = point.normalized();
  double var = 0.0;
  for (const Eigen::Vector3d& x : pf->particles()) {
    var += std::pow((x - point).dot(u), 2) / 4000.0;
  }
  const double range = point.norm();
  EXPECT_NEAR(std::sqrt(var), TruncatedNormal(range, 200.0, 0.1 * range).second,
              0.04 * 200.0);
  // Drawn again from the stream: not the first draw moved.
  const Eigen::Vector3d shift = pf->particles()[0] - first[0];
  EXPECT_GT((pf->particles()[1] - first[1] - shift).norm(), 1.0);
}

// --------------------------------------------- convergence to the batch

// n-point Gauss-Hermite rule for the standard normal (Golub-Welsch on the
// Jacobi matrix of the probabilists' Hermite polynomials): nodes, and
// weights that sum to 1.
void GaussHermite(int n, std::vector<double>& nodes,
                  std::vector<double>& weights) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) J(k, k - 1) = J(k - 1, k) = std::sqrt(k);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(J);
  nodes.resize(static_cast<std::size_t>(n));
  weights.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    nodes[static_cast<std::size_t>(i)] = solver.eigenvalues()(i);
    weights[static_cast<std::size_t>(i)] =
        std::pow(solver.eigenvectors()(0, i), 2);
  }
}

// The batch posterior of the same beliefs, on the spherical coordinates
// s = (r, theta, phi) of the object from the first UAV position (where the
// filter draws its prior): the eq 19 range prior N(g, a1 e_R^2), the first
// bearing with R_k at g, and every later bearing with R_k of eq 28 at
// |x(s) - X_k|, normaliser included (the weights use it).
//   mode: Gauss-Newton steps (the information J^T R^-1 J plus the
//     prior's) on the exact gradient of the negative log posterior F
//     (central differences), with a backtracking line search;
//   laplace: the inverse Hessian of F at the mode (central differences),
//     mapped into F_I. The Gauss-Newton information misses the
//     normaliser's curvature, the range information in the size of the
//     noise: with noisy bearings it makes the covariance's trace about 25 %
//     too large, so the Hessian is used;
//   mean, covariance: the posterior's own moments of x(s), by a
//     Gauss-Hermite rule of `points`^3 nodes on the Laplace approximation
//     (importance weights exp(-F) / its density). A particle filter
//     estimates these; the mean differs from the mode where the posterior
//     is skewed (along the range).
struct Posterior {
  Eigen::Vector3d mode, mean;
  Eigen::Matrix3d laplace, covariance;
};

Posterior BatchPosterior(const EstimatorOptions& o, const UavState& start,
                         const Bearing& first, double g,
                         const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<Bearing>& bearings, int points) {
  const double sigma_g =
      BearingNoiseSigma(g, o.m0, o.delta, o.width_of_view_rad());
  const double sigma_r = std::sqrt(o.a1) * o.e_r_fraction * g;
  auto sigma_at = [&](double r) {
    return BearingNoiseSigma(r, o.m0, o.delta, o.width_of_view_rad());
  };
  auto position = [&](const Eigen::Vector3d& s) {
    return Eigen::Vector3d(start.position + SphericalToCartesian<double>(s));
  };
  auto cost = [&](const Eigen::Vector3d& s) {
    double f = 0.5 * std::pow((s(0) - g) / sigma_r, 2) +
               0.5 * std::pow(WrapAngle(s(1) - first.azimuth) / sigma_g, 2) +
               0.5 * std::pow((s(2) - first.elevation) / sigma_g, 2);
    const Eigen::Vector3d x = position(s);
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      const Eigen::Vector3d d = x - positions[k];
      const Eigen::Vector2d h = BearingOf<double>(d);
      const double sigma = sigma_at(d.norm());
      const double e_az = WrapAngle(bearings[k].azimuth - h(0));
      const double e_el = bearings[k].elevation - h(1);
      f += 0.5 * (e_az * e_az + e_el * e_el) / (sigma * sigma) +
           2.0 * std::log(sigma);
    }
    return f;
  };
  auto information = [&](const Eigen::Vector3d& s) {
    Eigen::Matrix3d I =
        Eigen::Vector3d(1.0 / (sigma_r * sigma_r), 1.0 / (sigma_g * sigma_g),
                        1.0 / (sigma_g * sigma_g))
            .asDiagonal();
    const Eigen::Matrix3d J_s = SphericalToCartesianJacobian(s);
    const Eigen::Vector3d x = position(s);
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      const Eigen::Vector3d d = x - positions[k];
      const Eigen::Matrix<double, 2, 3> J = BearingJacobian<double>(d) * J_s;
      const double sigma = sigma_at(d.norm());
      I += J.transpose() * J / (sigma * sigma);
    }
    return I;
  };
  const Eigen::Vector3d h(1e-2, 1e-5, 1e-5);  // difference steps
  auto gradient = [&](const Eigen::Vector3d& s) {
    Eigen::Vector3d grad;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = h(i) * Eigen::Vector3d::Unit(i);
      grad(i) = (cost(s + e) - cost(s - e)) / (2.0 * h(i));
    }
    return grad;
  };
  Eigen::Vector3d s(g, first.azimuth, first.elevation);
  double f = cost(s);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const Eigen::Vector3d step = -information(s).ldlt().solve(gradient(s));
    double t = 1.0;
    while (t > 1e-6 && !(cost(s + t * step) <= f)) t *= 0.5;
    s += t * step;
    f = cost(s);
    if (std::abs(t * step(0)) < 1e-7 && (t * step).tail<2>().norm() < 1e-10) {
      break;
    }
  }
  Eigen::Matrix3d hessian;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d a = h(i) * Eigen::Vector3d::Unit(i);
      const Eigen::Vector3d b = h(j) * Eigen::Vector3d::Unit(j);
      hessian(i, j) = (cost(s + a + b) - cost(s + a - b) - cost(s - a + b) +
                       cost(s - a - b)) /
                      (4.0 * h(i) * h(j));
    }
  }
  const Eigen::Matrix3d C_s = (0.5 * (hessian + hessian.transpose())).inverse();
  const Eigen::Matrix3d J_s = SphericalToCartesianJacobian(s);
  Posterior out;
  out.mode = position(s);
  out.laplace = J_s * C_s * J_s.transpose();
  // The moments: E[x(s)] and Cov[x(s)] under exp(-F), s = mode + L z.
  const Eigen::Matrix3d L = C_s.llt().matrixL();
  std::vector<double> nodes, weights;
  GaussHermite(points, nodes, weights);
  double total = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  const std::size_t n = nodes.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      for (std::size_t c = 0; c < n; ++c) {
        const Eigen::Vector3d z(nodes[a], nodes[b], nodes[c]);
        const Eigen::Vector3d sz = s + L * z;
        const double w = weights[a] * weights[b] * weights[c] *
                         std::exp(f - cost(sz) + 0.5 * z.squaredNorm());
        const Eigen::Vector3d d = position(sz) - out.mode;
        total += w;
        first_moment += w * d;
        second_moment += w * d * d.transpose();
      }
    }
  }
  first_moment /= total;
  out.mean = out.mode + first_moment;
  out.covariance =
      second_moment / total - first_moment * first_moment.transpose();
  return out;
}

// The particle filter's errors against the batch posterior on a straight
// flight with parallax (12 s at 15 m/s towards a point 70 m short of an
// object 250 m ahead and 100 m to the side, one bearing per 0.02 s, range
// guess 1.2 x the range: the posterior's sigma is a few metres, where it is
// close to Gaussian), for
// N = 250, 2000, 16000: the mean's Mahalanobis distance sqrt(e^T C^-1 e)
// in the batch's units, and the relative error of the covariance's trace,
// each the RMS over four keys. `noise`: the bearings' noise in units of
// the filter's own sigma at the true range (0: noise-free).
struct ConvergenceErrors {
  std::array<double, 3> mean{}, trace{};
};
ConvergenceErrors ErrorsAgainstTheBatch(const EstimatorOptions& beliefs,
                                        double noise) {
  const Eigen::Vector3d object(250.0, 100.0, -30.0);
  const UavState start = StraightStart();
  const double g = 1.2 * (object - start.position).norm();
  std::mt19937 rng(20260101);
  std::normal_distribution<double> normal;
  auto measure = [&](const UavState& u) {
    const Eigen::Vector3d d = object - u.position;
    const double sigma =
        noise * BearingNoiseSigma(d.norm(), beliefs.m0, beliefs.delta,
                                  beliefs.width_of_view_rad());
    const Eigen::Vector2d b = BearingOf<double>(d);
    return Bearing{WrapAngle(b(0) + sigma * normal(rng)),
                   b(1) + sigma * normal(rng)};
  };
  const Bearing first = measure(start);
  std::vector<UavMotion> motions;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Bearing> bearings;
  UavState uav = start;
  for (int k = 0; k < 600; ++k) {
    motions.push_back({uav, Eigen::Vector3d::Zero(), kDt});
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
    positions.push_back(uav.position);
    bearings.push_back(measure(uav));
  }
  const Posterior batch =
      BatchPosterior(beliefs, start, first, g, positions, bearings, 16);
  // The reference's own accuracy: 12 nodes per axis give the same moments.
  const Posterior coarse =
      BatchPosterior(beliefs, start, first, g, positions, bearings, 12);
  const Eigen::Matrix3d information = batch.covariance.inverse();
  const Eigen::Vector3d gap = coarse.mean - batch.mean;
  EXPECT_LT(std::sqrt(gap.dot(information * gap)), 0.01);
  EXPECT_LT(std::abs(coarse.covariance.trace() / batch.covariance.trace() - 1),
            0.01);
  // The posterior is close to Gaussian: its mean is 0.13-0.15 sigma from
  // the mode, the Laplace covariance's trace 2-3 % below its own.
  const Eigen::Vector3d skew = batch.mean - batch.mode;
  EXPECT_LT(std::sqrt(skew.dot(information * skew)), 0.3);
  EXPECT_NEAR(batch.laplace.trace() / batch.covariance.trace(), 1.0, 0.1);

  const std::array<int, 3> sizes = {250, 2000, 16000};
  ConvergenceErrors errors;
  constexpr int kKeys = 4;
  for (std::size_t m = 0; m < sizes.size(); ++m) {
    for (int key = 0; key < kKeys; ++key) {
      EstimatorOptions options = beliefs;
      options.Section<ParticleFilterOptions>().particles = sizes[m];
      options.random_key = {static_cast<std::uint64_t>(key + 1), 0, 0};
      auto pf = MakeParticleFilter(options);
      EXPECT_TRUE(pf->Initialize(start, first, g).ok());
      for (std::size_t k = 0; k < motions.size(); ++k) {
        EXPECT_TRUE(pf->Predict(motions[k]).ok());
        UavState at;
        at.position = positions[k];
        const Status s = pf->Update(at, bearings[k]);
        if (!s.ok()) {
          ADD_FAILURE() << "N " << sizes[m] << " step " << k << ": "
                        << s.reason();
          return errors;
        }
      }
      const Eigen::Vector3d e = pf->InertialPosition(uav) - batch.mean;
      errors.mean[m] += e.dot(information * e) / kKeys;
      const double trace = pf->InertialCovariance(uav).trace();
      errors.trace[m] +=
          std::pow(trace / batch.covariance.trace() - 1.0, 2) / kKeys;
    }
    errors.mean[m] = std::sqrt(errors.mean[m]);
    errors.trace[m] = std::sqrt(errors.trace[m]);
    std::string key = "mean_sigma_N";
    key += std::to_string(sizes[m]);
    ::testing::Test::RecordProperty(key, std::to_string(errors.mean[m]));
    key = "trace_error_N";
    key += std::to_string(sizes[m]);
    ::testing::Test::RecordProperty(key, std::to_string(errors.trace[m]));
  }
  return errors;
}

// Monte Carlo error falls like 1/sqrt(N) (8x the particles: 1/2.8), the
// roughening's inflation of the covariance like h^2 ~ N^(-2/7) (8x: 1/1.8).
// `mean_bound` (in sigmas) and `trace_bound` bound the errors at N = 16000.
void ExpectConvergence(const ConvergenceErrors& e, double mean_bound,
                       double trace_bound) {
  EXPECT_LT(e.mean[2], 0.5 * e.mean[0]);
  EXPECT_LT(e.trace[2], 0.7 * e.trace[0]);
  EXPECT_LT(e.mean[2], mean_bound);
  EXPECT_LT(e.trace[2], trace_bound);
}

// Noise-free bearings. R_k is made flat in range (delta 1e-6: sigma = m0 w_v
// / 300 beyond a metre), because with the default delta the weights'
// normaliser -2 ln sigma(r_i) turns noise-free bearings into evidence of a
// near object: no noise is most likely where R_k is smallest, and the
// posterior follows them towards the UAV (docs/estimators.md).
// Measured (mean in sigmas, trace error): N 250 0.48, 0.85; N 2000 0.20,
// 0.46; N 16000 0.06, 0.24 (the particles' covariance is the larger: the
// roughening's inflation, 9 resamplings).
TEST(ParticleFilterTest, ConvergesToTheBatchPosteriorOnNoiseFreeBearings) {
  EstimatorOptions beliefs;
  beliefs.delta = 1e-6;
  ExpectConvergence(ErrorsAgainstTheBatch(beliefs, 0.0), 0.2, 0.3);
}

// Bearings with the noise the filter believes in (its default R_k of eq
// 28 at the true range; the batch posterior includes the normaliser).
// Noisy bearings make the weights uneven more often (about 25
// resamplings), and each roughening forgets a little of the past: the
// particles' covariance is 1.6 x the posterior's and the mean 0.9 sigma
// off it at N = 16000, alike for every key (a bias, not Monte Carlo
// error). Measured: N 250 2.42, 3.49; N 2000 1.60, 1.14; N 16000 0.88,
// 0.57 (docs/estimators.md, Particle filter).
TEST(ParticleFilterTest, ConvergesToTheBatchPosteriorOnNoisyBearings) {
  ExpectConvergence(ErrorsAgainstTheBatch(EstimatorOptions{}, 1.0), 1.2, 0.8);
}

}  // namespace
}  // namespace avoidlab
