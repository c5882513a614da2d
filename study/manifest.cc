#include "avoidlab/study/manifest.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <thread>

#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/study/monte_carlo.h"

#ifndef AVOIDLAB_GIT_HASH
#define AVOIDLAB_GIT_HASH "unknown"
#endif
#ifndef AVOIDLAB_BUILD_TYPE
#define AVOIDLAB_BUILD_TYPE "unknown"
#endif
#ifndef AVOIDLAB_VERSION
#define AVOIDLAB_VERSION "0.0.0"
#endif

namespace avoidlab {
namespace {

// Each track's estimator: the shared beliefs it reads (their keys) and
// what its native components are.
nlohmann::json TracksJson(const Config& config) {
  nlohmann::json tracks = nlohmann::json::object();
  for (const auto& [track, name] :
       {std::pair{"obstacles", &config.estimator.obstacles},
        std::pair{"destination", &config.estimator.destination}}) {
    const EstimatorRegistration* e = FindEstimator(*name);
    if (!e) continue;
    nlohmann::json reads = nlohmann::json::object();
    for (SharedBelief group : e->reads) {
      nlohmann::json keys = nlohmann::json::array();
      for (std::string_view key : SharedBeliefKeys(group)) {
        keys.push_back("estimator." + std::string(key));
      }
      reads[std::string(kSharedBeliefNames[static_cast<int>(group)])] = keys;
    }
    tracks[track] = {{"estimator", e->name},
                     {"reads", reads},
                     {"native_components", e->native_components}};
  }
  return tracks;
}

}  // namespace

Manifest::Manifest(const Config& config, nlohmann::json invocation)
    : started_utc_(UtcTimestamp(std::chrono::system_clock::now())),
      start_(std::chrono::steady_clock::now()) {
  common_["tool"] = "avoidlab";
  common_["invocation"] = std::move(invocation);
  common_["build"] = BuildAndHostInfo();
  common_["seed"] = config.monte_carlo.seed;
  common_["runs"] = config.monte_carlo.runs;
  common_["random_streams"] =
      "run i draws every random number from counter-based streams keyed by "
      "(seed, i, purpose, object, step): results do not depend on threads";
  common_["tracks"] = TracksJson(config);
  if (const std::string why = OneWorkerReason(config); !why.empty()) {
    common_["threads_note"] = why;
  }
  common_["config"] = ConfigToJson(config);
  common_["config_toml"] = DumpConfigToml(config);
}

double Manifest::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       start_)
      .count();
}

nlohmann::json Manifest::Json(std::string_view status, int threads) const {
  nlohmann::json m = common_;
  m["threads"] = threads;                                     // per process
  if (RunProcessCount() > 1) m["ranks"] = RunProcessCount();  // MPI
  m["started_utc"] = started_utc_;
  m["finished_utc"] = UtcTimestamp(std::chrono::system_clock::now());
  m["wall_seconds"] = elapsed_seconds();
  m["status"] = status;
  for (const auto& [key, value] : extra_.items()) m[key] = value;
  return m;
}

std::string Manifest::Text(std::string_view status, int threads) const {
  return Json(status, threads).dump(2) + "\n";
}

std::string UtcTimestamp(std::chrono::system_clock::time_point t) {
  const auto seconds = std::chrono::floor<std::chrono::seconds>(t);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", seconds);
}

nlohmann::json BuildAndHostInfo() {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return {{"version", AVOIDLAB_VERSION},
          {"git", AVOIDLAB_GIT_HASH},
          {"build_type", AVOIDLAB_BUILD_TYPE},
          {"estimators",
           std::vector<std::string>(RegisteredEstimatorNames().begin(),
                                    RegisteredEstimatorNames().end())},
          {"compiler", __VERSION__},
          {"host", host},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

}  // namespace avoidlab
