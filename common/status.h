#pragma once

#include <string>
#include <utility>

namespace avoidlab {

// Result of an operation that can fail for a reason worth reporting (a
// numerical failure inside one Monte Carlo run, a bad config value). Success
// carries no allocation, so the per-step hot path stays allocation free.
class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string reason) { return Status(std::move(reason)); }

  bool ok() const { return !failed_; }
  const std::string& reason() const { return reason_; }

 private:
  explicit Status(std::string reason)
      : failed_(true), reason_(std::move(reason)) {}
  bool failed_ = false;
  std::string reason_;
};

}  // namespace avoidlab
