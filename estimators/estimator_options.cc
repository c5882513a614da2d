#include "estimators/estimator_options.h"

#include "plant/spherical.h"

namespace avoidlab {

Eigen::Matrix3d EstimatorOptions::SphericalPrior(double e_r) const {
  // eq 19, w_v in radians (docs/NOTES.md §1.6).
  const double angle = m0 * width_of_view_rad() / 100.0;
  return Eigen::Vector3d(a1 * e_r * e_r, a2 * angle * angle, a3 * angle * angle)
      .asDiagonal();
}

Eigen::Matrix3d EstimatorOptions::CartesianPrior(
    const Eigen::Vector3d& relative, double e_r) const {
  const Eigen::Matrix3d J =
      SphericalToCartesianJacobian(CartesianToSpherical<double>(relative));
  const Eigen::Matrix3d cov = J * SphericalPrior(e_r) * J.transpose();
  return 0.5 * (cov + cov.transpose());
}

void EstimatorOptions::DescribeFields(FieldVisitor& v) {
  // Search bounds (tuning): several decades around the paper's values on a
  // log scale; the world's camera and process noise are never searched.
  const AppliesWhen spherical{
      "a track uses Q of eq 30 (spherical, inverse-depth or iterated EKF, "
      "spherical or inverse-depth UKF)",
      [this] { return UsesSphericalQ(); }};
  EnumMember(v, "obstacles", kEstimatorNames,
             "Estimator of every obstacle track (see `avoidlab estimators`).",
             obstacles);
  EnumMember(v, "destination", kEstimatorNames,
             "Estimator of the destination track.", destination);
  v.Real({"q_range", NonNegative(), "m^2/s or m^2",
          "Process noise Q on the range, eq 23 and eq 30 (paper: 0.2).",
          SearchLog(1e-6, 10.0), spherical},
         q_range);
  v.Real({"q_azimuth", NonNegative(), "rad^2/s or rad^2",
          "Process noise Q on the azimuth, eq 23 and eq 30 (paper: 0.025).",
          SearchLog(1e-8, 0.1), spherical},
         q_azimuth);
  v.Real({"q_elevation", NonNegative(), "rad^2/s or rad^2",
          "Process noise Q on the elevation, eq 23 and eq 30 (paper: 0.025).",
          SearchLog(1e-8, 0.1), spherical},
         q_elevation);
  EnumMember(v, "q_interpretation", kNoiseInterpretationNames,
             "continuous: Q is the spectral density of eq 23 (units per s); "
             "discrete: Q is added once per prediction interval "
             "(docs/NOTES.md §1.5).",
             q_interpretation);
  v.Real({"a1", Positive(), "",
          "P0 weight on the range variance a1 e_R^2, eq 19 (paper: 1). Only "
          "a1 e_r_fraction^2 enters P0.",
          SearchLog(1e-3, 10.0)},
         a1);
  v.Real({"a2", Positive(), "",
          "P0 weight on the azimuth variance a2 (m0 w_v/100)^2, eq 19 "
          "(paper: 2).",
          SearchLog(1e-2, 100.0)},
         a2);
  v.Real({"a3", Positive(), "",
          "P0 weight on the elevation variance a3 (m0 w_v/100)^2, eq 19 "
          "(paper: 2).",
          SearchLog(1e-2, 100.0)},
         a3);
  v.Real({"e_r_fraction", Positive(), "",
          "e_R of eq 19 as a fraction of the initial range guess (paper: "
          "50 % range uncertainty, 0.5).",
          SearchLog(0.05, 2.0)},
         e_r_fraction);
  v.Real({"m0", OpenClosed(0.0, 100.0), "%",
          "The filter's own initial percentage noise m0 for R_k, eq 16-17, "
          "eq 28, and for P0, eq 19 (paper: 20).",
          SearchLog(1.0, 100.0)},
         m0);
  v.Real({"delta", Open(0.0, 1.0), "",
          "The filter's own range shaping parameter delta for R_k, eq 16 "
          "(paper: 0.99).",
          SearchLinear(0.8, 0.999)},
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
  v.Section("cvode", "CVODE propagator of the spherical EKF.",
            [this](FieldVisitor& s) { cvode.DescribeFields(s); });
  v.Section("cartesian", "Cartesian EKF and Cartesian UKF.",
            [this](FieldVisitor& s) { cartesian.DescribeFields(s); },
            {"a track uses cartesian_ekf or ukf_cartesian", [this] {
               return Uses(EstimatorKind::kCartesianEkf) ||
                      Uses(EstimatorKind::kCartesianUkf);
             }});
  v.Section("iterated", "Iterated spherical EKF.",
            [this](FieldVisitor& s) { iterated.DescribeFields(s); },
            {"a track uses iterated_ekf",
             [this] { return Uses(EstimatorKind::kIteratedEkf); }});
  v.Section("ukf", "Unscented Kalman filters (scaled unscented transform).",
            [this](FieldVisitor& s) { ukf.DescribeFields(s); },
            {"a track uses a UKF", [this] { return UsesUkf(); }});
  v.Section("smoother", "Batch Ceres smoother.",
            [this](FieldVisitor& s) { smoother.DescribeFields(s); },
            {"a track uses batch_smoother",
             [this] { return Uses(EstimatorKind::kBatchSmoother); }});
}

}  // namespace avoidlab
