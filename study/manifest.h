#pragma once

// manifest.json, the first and last file of every command's output: the
// full resolved config (as JSON and as TOML that reads back to it), each
// track's estimator (the shared beliefs it reads, its native components), seed,
// runs, threads (and MPI ranks), the version, git hash, build type, the
// registered estimators, compiler and host, start and end time, the command
// line, the status, and what the command adds of its own.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace avoidlab {

struct Config;

class Manifest {
 public:
  // A command started now with `config` and `invocation` (its command and
  // arguments).
  Manifest(const Config& config, nlohmann::json invocation);

  // Keys of the command's own ("run_index", "compare", ...), set or
  // replaced; they may override the common ones ("runs").
  nlohmann::json& extra() { return extra_; }

  // The manifest as JSON and as the file's text, with `status`, `threads`
  // (per process) and the time since the start.
  nlohmann::json Json(std::string_view status, int threads) const;
  std::string Text(std::string_view status, int threads) const;

  const std::string& started_utc() const { return started_utc_; }
  double elapsed_seconds() const;

 private:
  nlohmann::json common_;
  nlohmann::json extra_ = nlohmann::json::object();
  std::string started_utc_;
  std::chrono::steady_clock::time_point start_;
};

std::string UtcTimestamp(std::chrono::system_clock::time_point t);

// version, git hash, build type, the registered estimators, compiler, host
// name, hardware threads.
nlohmann::json BuildAndHostInfo();

}  // namespace avoidlab
