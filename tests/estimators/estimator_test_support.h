#pragma once

// Helpers shared by the estimator tests.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <functional>
#include <numbers>
#include <set>
#include <string>
#include <string_view>

#include "common/fields.h"
#include "plant/bearing.h"
#include "plant/uav.h"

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
               const std::function<void(FieldVisitor&)>&) override {}
  void Real(const RealField& field, double&) override {
    all.insert(std::string(field.name));
    if (field.tunable) tunable.insert(std::string(field.name));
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
  std::set<std::string> all, tunable;
};

}  // namespace avoidlab::testing_support
