#pragma once

// Helpers shared by the estimator tests.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <string_view>

#include "avoidlab/common/fields.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab::testing_support {

inline constexpr double kDt = 0.02;  // s, 50 Hz
inline constexpr double kWidthOfViewRad = 120.0 * std::numbers::pi / 180.0;

inline ::testing::AssertionResult Contains(const std::string& text,
                                           std::string_view part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "\"" << text << "\" does not contain \"" << part << "\"";
}

// Symmetric to 1e-9 relative and Cholesky succeeds.
inline ::testing::AssertionResult IsSpd(const Eigen::Matrix3d& P) {
  if (!P.allFinite()) return ::testing::AssertionFailure() << "non-finite P";
  const double asym = (P - P.transpose()).norm();
  if (asym > 1e-9 * P.norm()) {
    return ::testing::AssertionFailure() << "asymmetry " << asym << ":\n" << P;
  }
  if (Eigen::LLT<Eigen::Matrix3d>(P).info() != Eigen::Success) {
    return ::testing::AssertionFailure() << "not positive definite:\n" << P;
  }
  return ::testing::AssertionSuccess();
}

// Largest |P_ij - R_ij| / sqrt(R_ii R_jj): a covariance error in units of
// the reference's standard deviations, so range and angle entries count
// alike.
inline double CovarianceError(const Eigen::Matrix3d& P,
                              const Eigen::Matrix3d& R) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      e = std::max(e,
                   std::abs(P(i, j) - R(i, j)) / std::sqrt(R(i, i) * R(j, j)));
    }
  }
  return e;
}

// Noise-free bearing of `object` seen from `origin`.
inline Bearing TrueBearing(const Eigen::Vector3d& object,
                           const Eigen::Vector3d& origin) {
  const Eigen::Vector2d b = BearingOf<double>(Eigen::Vector3d(object - origin));
  return {b(0), b(1)};
}
inline Bearing TrueBearing(const Eigen::Vector3d& object, const UavState& uav) {
  return TrueBearing(object, uav.position);
}

// At the origin, flying along x at 15 m/s.
inline UavState StraightStart() {
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  return uav;
}

// Collects the field names (and the tunable ones) of one Options struct,
// without descending into sub-sections.
class FieldCollector final : public FieldVisitor {
 public:
  void Section(std::string_view, std::string_view,
               const std::function<void(FieldVisitor&)>&,
               const AppliesWhen&) override {}
  void Real(const RealField& field, double&) override {
    all.insert(std::string(field.name));
    if (field.tunable.has_value()) tunable.insert(std::string(field.name));
  }
  void Integer(const IntegerField& field, long long&) override {
    all.insert(std::string(field.name));
  }
  void Boolean(const BooleanField& field, bool&) override {
    all.insert(std::string(field.name));
  }
  void Choice(const ChoiceField& field, int&) override {
    all.insert(std::string(field.name));
  }
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField&, std::vector<long long>&) override {}
  void RealList(const RealListField&, std::vector<double>&) override {}
  void BoundsTable(const BoundsTableField&, BoundsOverrides&) override {}
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  void TableList(const TableListField&, TableListAccess&) override {}
  std::set<std::string> all, tunable;
};

// Bearing of `relative` corrupted with sigma(true range) of eq 16-17 at the
// paper's camera (m0 = 20, delta = 0.99, w_v = 120 deg).
inline Bearing NoisyBearing(const Eigen::Vector3d& relative,
                            std::normal_distribution<double>& normal,
                            std::mt19937& rng) {
  const double sigma =
      BearingNoiseSigma(relative.norm(), 20.0, 0.99, kWidthOfViewRad);
  const Eigen::Vector2d b = BearingOf<double>(relative);
  return Bearing{WrapAngle(b(0) + sigma * normal(rng)),
                 b(1) + sigma * normal(rng)};
}

// A manoeuvring UAV 10 m from the object: the hardest case of docs/NOTES.md §6.
inline UavMotion CloseManoeuvre(double dt) {
  UavMotion motion;
  motion.start.position = Eigen::Vector3d(3.0, -1.0, 2.0);
  motion.start.velocity = Eigen::Vector3d(15.0, 3.0, -2.0);
  motion.acceleration = Eigen::Vector3d(0.0, 12.0, -8.0);
  motion.dt = dt;
  return motion;
}

// A fixed, well-conditioned correlated covariance.
inline Eigen::Matrix3d SomeCovariance() {
  Eigen::Matrix3d L;
  L << 3.0, 0.0, 0.0,  //
      0.05, 0.1, 0.0,  //
      -0.02, 0.03, 0.08;
  return L * L.transpose();
}

// 50 seeded runs: a 10 s straight pre-run, then 6 s of lateral manoeuvres,
// bearings corrupted with sigma(true range) of eq 16-17 at m0 = 20,
// delta = 0.99, w_v = 120 deg. P must be SPD after the initialisation and
// after every predict and every update. Call under ASSERT_NO_FATAL_FAILURE.
inline void ExpectSpdUnderNoisyBearings(
    const std::function<std::unique_ptr<Estimator>()>& make) {
  for (int run = 0; run < 50; ++run) {
    std::mt19937 rng(1000 + run);
    std::uniform_real_distribution<double> along(300.0, 500.0);
    std::uniform_real_distribution<double> offset(-40.0, 40.0);
    std::uniform_real_distribution<double> guess(0.5, 1.5);
    std::normal_distribution<double> normal;
    const Eigen::Vector3d object(along(rng), offset(rng), offset(rng));
    UavState uav;
    uav.velocity = Eigen::Vector3d(15.0, 2.0, -1.0);
    const std::unique_ptr<Estimator> e = make();
    auto measure = [&] {
      return NoisyBearing(object - uav.position, normal, rng);
    };
    ASSERT_TRUE(e->Initialize(uav, measure(), guess(rng) * object.norm()).ok());
    ASSERT_TRUE(IsSpd(e->Native().P));
    for (int k = 0; k < 800; ++k) {
      const double t = k * kDt;
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      if (t >= 10.0) {
        a = t < 13.0 ? Eigen::Vector3d(0.0, 8.0, -5.0)
                     : Eigen::Vector3d(0.0, -8.0, 5.0);
      }
      const Status p = e->Predict({uav, a, kDt});
      ASSERT_TRUE(p.ok()) << "run " << run << " step " << k << ": "
                          << p.reason();
      ASSERT_TRUE(IsSpd(e->Native().P))
          << "run " << run << " after predict " << k;
      uav = PropagateUav(uav, a, kDt);
      const Status u = e->Update(uav, measure());
      ASSERT_TRUE(u.ok()) << "run " << run << " step " << k << ": "
                          << u.reason();
      ASSERT_TRUE(IsSpd(e->Native().P))
          << "run " << run << " after update " << k;
    }
  }
}

}  // namespace avoidlab::testing_support
