#pragma once

// Options of the particle filter ([estimator.particle_filter]): the number
// of particles, when to resample, and the roughening after a resampling
// (docs/estimators.md, Particle filter). The shared beliefs (the eq 19
// range prior, the filter's own m0, delta, w_v for R_k, min_range) live one
// level up in EstimatorBeliefs.

#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct ParticleFilterOptions {
  // Its section, [estimator.particle_filter] (options_section.h).
  static constexpr std::string_view kSection = "particle_filter";
  static constexpr std::string_view kSectionDoc =
      "Particle filter: particles, resampling threshold, roughening.";

  // N, allocated once when the track is made. The cost of a step is linear
  // in N (docs/estimators.md gives the measured figures).
  int particles = 1000;
  // Resample when the effective sample size 1 / sum w_i^2 falls below this
  // fraction of N (1: after every update).
  double resample_ess = 0.5;
  // Roughening after a resampling: Gaussian jitter of covariance
  // (h bandwidth_scale)^2 Sigma, Sigma the weighted covariance before the
  // resampling, h = (4 / (5 N))^(1/7) the Gaussian kernel's bandwidth in 3
  // dimensions. 0: no jitter (a static state then never regains diversity).
  double bandwidth_scale = 1.0;

  void DescribeFields(FieldVisitor& v) {
    IntegerMember(v,
                  {"particles", 16, 100000,
                   "Number of particles N, allocated when the track starts "
                   "(168 bytes each in particle_filter, 112 in "
                   "cv_particle_filter); the cost per step is linear in N.",
                   OnRequest(SearchLog(100, 10000))},
                  particles);
    v.Real({"resample_ess", OpenClosed(0.0, 1.0), "",
            "Systematic resampling when the effective sample size 1 / sum "
            "w_i^2 falls below resample_ess N (1: after every update).",
            SearchLinear(0.1, 1.0)},
           resample_ess);
    v.Real({"bandwidth_scale", NonNegative(), "",
            "Roughening after a resampling: jitter of covariance (h "
            "bandwidth_scale)^2 Sigma, h = (4/(5N))^(1/7), Sigma the "
            "weighted covariance before it (0: none).",
            SearchLinear(0.0, 2.0)},
           bandwidth_scale);
  }
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.particle_filter");
  }
};

}  // namespace avoidlab
