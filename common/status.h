#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>

namespace avoidlab {

// What kind of failure a Status reports: a stable code for counting and
// filtering (summary.json, runs.csv), beside the free-text detail.
enum class FailureCode {
  kNone = 0,
  kRangeBelowMinimum,    // a range estimate or guess below min_range
  kNotPositiveDefinite,  // P, S or a prior lost positive definiteness
  kNonFinite,            // NaN or infinity in an input or a result
  kPropagator,           // the covariance propagator (CVODE, RK4) failed
  kSolver,               // the batch smoother's solver failed
  kInvalidState,         // used before initialisation, bad geometry
  kException,            // an exception inside one Monte Carlo run
  kOther,
};
inline constexpr std::array<std::string_view, 9> kFailureCodeNames = {
    "none",          "range_below_minimum", "not_positive_definite",
    "non_finite",    "propagator",          "solver",
    "invalid_state", "exception",           "other"};

// Result of an operation that can fail for a reason worth reporting (a
// numerical failure inside one Monte Carlo run, a bad config value). Success
// carries no allocation, so the per-step hot path stays allocation free.
class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string reason) {
    return Status(FailureCode::kOther, std::move(reason));
  }
  static Status Error(FailureCode code, std::string reason) {
    return Status(code, std::move(reason));
  }

  bool ok() const { return code_ == FailureCode::kNone; }
  FailureCode code() const { return code_; }
  const std::string& reason() const { return reason_; }

 private:
  Status(FailureCode code, std::string reason)
      : code_(code == FailureCode::kNone ? FailureCode::kOther : code),
        reason_(std::move(reason)) {}
  FailureCode code_ = FailureCode::kNone;
  std::string reason_;
};

}  // namespace avoidlab
