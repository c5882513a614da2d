#pragma once

// Options of the Cartesian EKF ([estimator.cartesian]). The shared beliefs
// (P0 weights a1..a3, e_R, the filter's own m0, delta, w_v for R_k,
// min_range) live one level up in EstimatorOptions; these are the ones only
// the Cartesian filter has.

#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// Coordinates of the Cartesian EKF's state.
//   inertial: the obstacle's position X_ob in F_I, static (X_ob' = 0);
//   relative: X_r = X_ob - X in F_U (eq 1), X_r' = -V of the known UAV.
// Both see the same measurement (eq 6b-6c of X_ob - X). With consistent UAV
// positions they give the same inertial estimate; they differ when the
// UAV positions handed to Update do not follow the integrated UAV motion
// (the truth-only UAV position noise of docs/NOTES.md §1.9): the inertial
// filter uses the reported position, the relative one has only its motion
// model.
enum class CartesianFrame { kInertial = 0, kRelative = 1 };
inline constexpr std::array<std::string_view, 2> kCartesianFrameNames = {
    "inertial", "relative"};

struct CartesianEkfOptions {
  // Its section, [estimator.cartesian] (options_section.h).
  static constexpr std::string_view kSection = "cartesian";
  static constexpr std::string_view kSectionDoc =
      "Cartesian-position filters (cartesian_ekf, ukf_cartesian, the "
      "components of rp_ekf): the state frame and its process noise.";

  CartesianFrame frame = CartesianFrame::kInertial;
  // Isotropic spectral density of the state's process noise, P += q dt I per
  // prediction interval (continuous-time, docs/NOTES.md §1.5). A stationary
  // obstacle seen from a known UAV position has no process noise, so 0 is the
  // exact model for the inertial frame; a small floor keeps the filter from
  // collapsing on linearisation error (docs/NOTES.md §5). In the relative frame
  // it must also absorb any unmodelled UAV position noise (process_noise.q_*).
  double q_position = 0.01;  // m^2/s

  void DescribeFields(FieldVisitor& v) {
    EnumMember(v, "frame", kCartesianFrameNames,
               "State coordinates: inertial (the obstacle's position in F_I, "
               "static) or relative (X_ob - X, moved by the known UAV "
               "velocity); rp_ekf's components are always inertial.",
               frame);
    v.Real({"q_position", NonNegative(), "m^2/s",
            "Isotropic process-noise spectral density on the Cartesian "
            "position state, P += q_position dt I per prediction (0 is exact "
            "for a static obstacle in the inertial frame).",
            SearchLog(1e-6, 10.0)},
           q_position);
  }
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.cartesian");
  }
};

}  // namespace avoidlab
