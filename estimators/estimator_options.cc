#include "avoidlab/estimators/estimator_options.h"

#include <fmt/format.h>

#include <deque>

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

Eigen::Matrix3d EstimatorBeliefs::SphericalPrior(double e_r) const {
  // eq 19, w_v in radians (docs/NOTES.md §1.6).
  const double angle = m0 * width_of_view_rad() / 100.0;
  return Eigen::Vector3d(a1 * e_r * e_r, a2 * angle * angle, a3 * angle * angle)
      .asDiagonal();
}

Eigen::Matrix3d EstimatorBeliefs::CartesianPrior(
    const Eigen::Vector3d& relative, double e_r) const {
  const Eigen::Matrix3d J =
      SphericalToCartesianJacobian(CartesianToSpherical<double>(relative));
  const Eigen::Matrix3d cov = J * SphericalPrior(e_r) * J.transpose();
  return 0.5 * (cov + cov.transpose());
}

std::vector<std::string_view> SharedBeliefKeys(SharedBelief group) {
  switch (group) {
    case SharedBelief::kProcessNoise:
      return {"q_range", "q_azimuth", "q_elevation", "q_interpretation"};
    case SharedBelief::kRangePrior:
      return {"a1", "e_r_fraction", "e_r"};
    case SharedBelief::kAnglePrior:
      return {"a2", "a3", "m0", "width_of_view_deg"};
    case SharedBelief::kMeasurementNoise:
      return {"m0", "delta", "width_of_view_deg"};
    case SharedBelief::kPropagator:
      return {"propagator", "rk4_substeps", "rk4_covariance", "cvode"};
  }
  return {};
}

namespace {

// "spherical_ekf, inverse_depth_ekf or ukf_spherical".
std::string NameList(const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) list += i + 1 == names.size() ? " or " : ", ";
    list += names[i];
  }
  return list;
}

// The choice of estimator.obstacles / destination: a registered name, kept
// as text. An unregistered one (set by a program) is offered as one more
// choice, so every visitor sees a valid index; Validate reports it.
void EstimatorName(FieldVisitor& v, std::string_view key, std::string_view doc,
                   std::string& name) {
  const std::span<const std::string_view> registered =
      RegisteredEstimatorNames();
  std::vector<std::string_view> names(registered.begin(), registered.end());
  const std::string current = name;
  auto it = std::find(names.begin(), names.end(), current);
  if (it == names.end()) it = names.insert(names.end(), current);
  int index = static_cast<int>(it - names.begin());
  v.Choice(ChoiceField{key, names, doc}, index);
  if (index >= 0 && index < static_cast<int>(names.size())) {
    name = std::string(names[static_cast<std::size_t>(index)]);
  }
}

}  // namespace

void EstimatorBeliefs::DescribeFields(FieldVisitor& v,
                                      const SharedBeliefConditions& when) {
  using enum SharedBelief;
  auto readers = [&when](std::initializer_list<SharedBelief> groups) {
    return when ? when(groups) : AppliesWhen{};
  };
  const AppliesWhen process_noise = readers({kProcessNoise});
  const AppliesWhen range_prior = readers({kRangePrior});
  const AppliesWhen angle_prior = readers({kAnglePrior});
  const AppliesWhen measurement_noise = readers({kMeasurementNoise});
  const AppliesWhen camera_model = readers({kAnglePrior, kMeasurementNoise});
  const AppliesWhen propagation = readers({kPropagator});
  // Search bounds (tuning): several decades around the paper's values on a
  // log scale; the world's camera and process noise are never searched.
  v.Real({"q_range", NonNegative(), "m^2/s or m^2",
          "Process noise Q on the range, eq 23 and eq 30 (paper: 0.2).",
          SearchLog(1e-6, 10.0), process_noise},
         q_range);
  v.Real({"q_azimuth", NonNegative(), "rad^2/s or rad^2",
          "Process noise Q on the azimuth, eq 23 and eq 30 (paper: 0.025).",
          SearchLog(1e-8, 0.1), process_noise},
         q_azimuth);
  v.Real({"q_elevation", NonNegative(), "rad^2/s or rad^2",
          "Process noise Q on the elevation, eq 23 and eq 30 (paper: 0.025).",
          SearchLog(1e-8, 0.1), process_noise},
         q_elevation);
  EnumMember(v, "q_interpretation", kNoiseInterpretationNames,
             "continuous: Q is the spectral density of eq 23 (units per s); "
             "discrete: Q is added once per prediction interval "
             "(docs/NOTES.md §1.5).",
             q_interpretation);
  v.Real({"a1", Positive(), "",
          "P0 weight on the range variance a1 e_R^2, eq 19 (paper: 1). Only "
          "a1 e_r_fraction^2 enters P0.",
          SearchLog(1e-3, 10.0), range_prior},
         a1);
  v.Real({"a2", Positive(), "",
          "P0 weight on the azimuth variance a2 (m0 w_v/100)^2, eq 19 "
          "(paper: 2).",
          SearchLog(1e-2, 100.0), angle_prior},
         a2);
  v.Real({"a3", Positive(), "",
          "P0 weight on the elevation variance a3 (m0 w_v/100)^2, eq 19 "
          "(paper: 2).",
          SearchLog(1e-2, 100.0), angle_prior},
         a3);
  v.Real({"e_r_fraction", Positive(), "",
          "e_R of eq 19 as a fraction of the initial range guess (paper: "
          "50 % range uncertainty, 0.5).",
          SearchLog(0.05, 2.0), range_prior},
         e_r_fraction);
  v.Real({"e_r", NonNegative(), "m",
          "e_R of eq 19 fixed in metres, whatever the range guess (a prior "
          "of known spread, as the bearings-only benchmark's); 0: "
          "e_r_fraction times the guess.",
          std::nullopt, range_prior},
         e_r);
  v.Real({"m0", OpenClosed(0.0, 100.0), "%",
          "The filter's own initial percentage noise m0 for R_k, eq 16-17, "
          "eq 28, and for P0, eq 19 (paper: 20).",
          SearchLog(1.0, 100.0), camera_model},
         m0);
  v.Real({"delta", Open(0.0, 1.0), "",
          "The filter's own range shaping parameter delta for R_k, eq 16 "
          "(paper: 0.99).",
          SearchLinear(0.8, 0.999), measurement_noise},
         delta);
  v.Real({"width_of_view_deg", OpenClosed(0.0, 180.0), "deg",
          "The filter's own width of view w_v, used in radians in eq 17, 19 "
          "and 28 (paper: 120)."},
         width_of_view_deg);
  EnumMember(v, "propagator", kPropagatorNames,
             "Spherical, inverse-depth and iterated EKF: integrator of eq "
             "22-23 over each prediction "
             "interval (rk4: joint (x, P) Runge-Kutta; cvode: SUNDIALS "
             "CVODE; discrete: first-order / Van Loan step).",
             propagator);
  IntegerMember(v,
                {"rk4_substeps", 1, 1000,
                 "Equal RK4 sub-steps per prediction interval (docs/NOTES.md "
                 "§6: one is enough at dt <= 0.1 s); also the spherical and "
                 "inverse-depth UKFs' sigma-point integrator."},
                rk4_substeps);
  EnumMember(v, "rk4_covariance", kRk4CovarianceNames,
             "rk4 propagator: joint (RK4 on the (x, P) system of eq 22-23) "
             "or transition (RK4 on x, Phi' = A Phi and the noise part S' = "
             "A S + S A^T + Q from 0, then P = Phi P Phi^T + S: the "
             "congruence keeps P positive definite).",
             rk4_covariance);
  v.Real({"min_range", Positive(), "m",
          "A range estimate below this is reported as a numerical failure "
          "of the run."},
         min_range);
  v.Section(
      "cvode",
      "CVODE propagator of eq 22-23 (spherical, inverse-depth and iterated "
      "EKF).",
      [this](FieldVisitor& s) { cvode.DescribeFields(s); }, propagation);
}

void EstimatorOptions::DescribeFields(FieldVisitor& v) {
  EstimatorName(v, "obstacles",
                "Estimator of every obstacle track (see `avoidlab "
                "estimators`).",
                obstacles);
  EstimatorName(v, "destination", "Estimator of the destination track.",
                destination);
  // Each group's tunables apply when a track flies one of its readers.
  std::deque<std::string> descriptions;  // alive for the whole visit
  auto readers = [this,
                  &descriptions](std::initializer_list<SharedBelief> groups) {
    std::vector<std::string> names;
    for (const EstimatorRegistration& e : RegisteredEstimators()) {
      if (std::any_of(groups.begin(), groups.end(),
                      [&e](SharedBelief g) { return e.Reads(g); })) {
        names.push_back(e.name);
      }
    }
    // "the eq 19 angle prior or the R_k model".
    constexpr std::array<std::string_view, 5> kWhat = {
        "Q of eq 30", "the eq 19 range prior", "the eq 19 angle prior",
        "the R_k model", "the propagator"};
    std::string what;
    for (SharedBelief g : groups) {
      what += (what.empty() ? "" : " or ") +
              std::string(kWhat[static_cast<int>(g)]);
    }
    descriptions.push_back(
        names.empty() ? "a track reads " + what + " (no registered estimator)"
                      : "a track reads " + what + " (" + NameList(names) + ")");
    return AppliesWhen{descriptions.back(),
                       [this, names] { return UsesAny(names); }};
  };
  EstimatorBeliefs::DescribeFields(v, readers);
  // Every registered estimator's own sections, in registration order.
  for (const RegisteredSection& r : RegisteredSections()) {
    OptionsSectionValue& value =
        sections.Materialize(r.section.defaults->Identity());
    std::vector<std::string> users = r.users;
    const std::string when = "a track uses " + NameList(users);
    v.Section(r.section.name, r.section.doc,
              [&value](FieldVisitor& s) { value.DescribeFields(s); },
              {when, [this, users] { return UsesAny(users); }});
  }
}

bool EstimatorOptions::UsesAny(const std::vector<std::string>& names) const {
  return std::any_of(names.begin(), names.end(),
                     [this](const std::string& name) { return Uses(name); });
}

Status EstimatorOptions::Validate() const {
  for (const auto& [key, name] : {std::pair{"obstacles", &obstacles},
                                  std::pair{"destination", &destination}}) {
    if (!FindEstimator(*name)) {
      return Status::Error(fmt::format(
          "estimator.{}: '{}' is not a registered estimator; registered: {}",
          key, *name, RegisteredEstimatorList()));
    }
  }
  if (Status s = CheckOptionFields(*this, "estimator"); !s.ok()) return s;
  return sections.Validate();
}

}  // namespace avoidlab
