#include "avoidlab/testing/runtime_conformance.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <random>

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/testing/conformance_flight.h"

namespace avoidlab::testing_support {
namespace {

ConformanceCheck Pass(std::string name, std::string detail = {}) {
  return {std::move(name), true, std::move(detail)};
}
ConformanceCheck Fail(std::string name, std::string detail) {
  return {std::move(name), false, std::move(detail)};
}

ConformanceCheck CovarianceEveryStep(std::string_view name,
                                     const EstimatorOptions& options,
                                     int runs) {
  const char* check = "covariance symmetric positive definite every step";
  WeavingFlight flight;
  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(1000 + run);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> guess(0.5, 1.5);
    auto e = MakeEstimator(name, options);
    UavState uav = WeavingFlight::Start();
    Eigen::Vector3d rel = flight.obstacle - uav.position;
    auto noisy = [&](const Eigen::Vector3d& r) {
      const double sigma = BearingNoiseSigma(r.norm(), 20.0, 0.99,
                                             120.0 * std::numbers::pi / 180);
      return BearingFrom(r, sigma * Eigen::Vector2d(normal(rng), normal(rng)));
    };
    if (Status s = e->Initialize(uav, noisy(rel), rel.norm() * guess(rng));
        !s.ok()) {
      return Fail(check,
                  fmt::format("run {}: initialize: {}", run, s.reason()));
    }
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d a = WeavingFlight::Acceleration(k);
      if (Status s = e->Predict({uav, a, WeavingFlight::kDt}); !s.ok()) {
        return Fail(check, fmt::format("run {} step {}: predict: {}", run, k,
                                       s.reason()));
      }
      uav = PropagateUav(uav, a, WeavingFlight::kDt);
      rel = flight.obstacle - uav.position;
      if (Status s = e->Update(uav, noisy(rel)); !s.ok()) {
        return Fail(check, fmt::format("run {} step {}: update: {}", run, k,
                                       s.reason()));
      }
      if (!SymmetricPositiveDefinite(e->Native().P) ||
          !SymmetricPositiveDefinite(e->InertialCovariance(uav))) {
        return Fail(check, fmt::format("run {} step {}: P is not symmetric "
                                       "positive definite",
                                       run, k));
      }
    }
  }
  return Pass(check, fmt::format("{} flights x 1000 steps", runs));
}

ConformanceCheck NoiseFreeConvergence(std::string_view name,
                                      EstimatorOptions options) {
  const char* check = "noise-free bearings with parallax converge";
  options.q_azimuth /= 100.0;
  options.q_elevation /= 100.0;
  WeavingFlight flight;
  auto e = MakeEstimator(name, options);
  UavState uav = WeavingFlight::Start();
  const double range = (flight.obstacle - uav.position).norm();
  const auto exact = [&] {
    return BearingFrom(flight.obstacle - uav.position, Eigen::Vector2d::Zero());
  };
  if (Status s = e->Initialize(uav, exact(), 1.4 * range); !s.ok()) {
    return Fail(check, "initialize: " + s.reason());
  }
  for (int k = 0; k < WeavingFlight::kSteps; ++k) {
    const Eigen::Vector3d a = WeavingFlight::Acceleration(k);
    Status s = e->Predict({uav, a, WeavingFlight::kDt});
    uav = PropagateUav(uav, a, WeavingFlight::kDt);
    if (s.ok()) s = e->Update(uav, exact());
    if (!s.ok()) return Fail(check, fmt::format("step {}: {}", k, s.reason()));
  }
  const double error = (e->InertialPosition(uav) - flight.obstacle).norm();
  const std::string detail =
      fmt::format("final error {:.3g} m of a {:.0f} m range", error, range);
  return error < 0.01 * range ? Pass(check, detail) : Fail(check, detail);
}

ConformanceCheck Reinitialization(std::string_view name,
                                  const EstimatorOptions& options) {
  const char* check = "re-initialisation keeps the inertial point";
  auto e = MakeEstimator(name, options);
  UavState uav = WeavingFlight::Start();
  Status s = e->Initialize(uav, {0.2, -0.1}, 350.0);
  for (int k = 0; s.ok() && k < 50; ++k) {
    s = e->Predict({uav, Eigen::Vector3d::Zero(), 0.02});
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.02);
    if (s.ok()) s = e->Update(uav, {0.2 + 0.001 * k, -0.1});
  }
  const Eigen::Vector3d point(250.0, 80.0, -30.0);
  if (s.ok()) s = e->Reinitialize(uav, point);
  if (!s.ok()) return Fail(check, s.reason());
  const double error = (e->InertialPosition(uav) - point).norm();
  if (!(error < 1e-9 * point.norm())) {
    return Fail(check, fmt::format("estimate {:.3g} m off the point", error));
  }
  if (!SymmetricPositiveDefinite(e->InertialCovariance(uav))) {
    return Fail(check, "P not symmetric positive definite after it");
  }
  return Pass(check);
}

ConformanceCheck MetricsSeam(std::string_view name,
                             const EstimatorOptions& options) {
  const char* check = "NativeOf, NativeError and the innovation report";
  auto e = MakeEstimator(name, options);
  UavState uav = WeavingFlight::Start();
  if (Status s = e->Initialize(uav, {0.2, -0.1}, 350.0); !s.ok()) {
    return Fail(check, s.reason());
  }
  const Eigen::Vector3d estimate = e->InertialPosition(uav);
  if (!(NativeError(*e, uav, estimate).norm() < 1e-9 * estimate.norm())) {
    return Fail(check, "NativeOf(the estimate) is not the native state");
  }
  if (!(NativeError(*e, uav, estimate + Eigen::Vector3d(5, 5, 5)).norm() >
        1e-6)) {
    return Fail(check, "a displaced object gives no native error");
  }
  Status s = e->Predict({uav, Eigen::Vector3d::Zero(), 0.02});
  uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.02);
  if (s.ok()) s = e->Update(uav, {0.25, -0.08});
  if (!s.ok()) return Fail(check, s.reason());
  const Innovation& in = e->LastInnovation();
  if (in.valid && Eigen::LLT<Eigen::Matrix2d>(in.S).info() != Eigen::Success) {
    return Fail(check, "the innovation's S is not positive definite");
  }
  const Status bad = e->Update(uav, {std::nan(""), 0.0});
  if (bad.code() != FailureCode::kNonFinite) {
    return Fail(check, "a non-finite bearing is not refused as non_finite");
  }
  return Pass(check, in.valid ? "innovation reported" : "no innovation");
}

}  // namespace

std::vector<ConformanceCheck> RunConformanceChecks(
    std::string_view name, const EstimatorOptions& options, int spd_runs) {
  if (!FindEstimator(name)) {
    return {
        Fail("registered", fmt::format("{} is not registered; registered: {}",
                                       name, RegisteredEstimatorList()))};
  }
  return {Pass("registered"), CovarianceEveryStep(name, options, spd_runs),
          NoiseFreeConvergence(name, options), Reinitialization(name, options),
          MetricsSeam(name, options)};
}

}  // namespace avoidlab::testing_support
