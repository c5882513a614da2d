#pragma once

// How the camera's detections are given to the tracks (docs/world.md,
// False alarms and data association). perfect is the paper's world: each
// object's bearing goes to its own track, and false alarms are dropped.
// gnn, pda and jpda receive the detections without labels: each frame
// they gate them on the tracks' predicted bearings, assign them (global
// nearest neighbour: an optimal assignment; pda: a probability-weighted
// combined bearing per track; jpda: the same weights taken jointly),
// start tracks from detections no track takes (M of N) and delete tracks
// that go unseen.

#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/status.h"

namespace avoidlab {

enum class AssociationMethod { kPerfect = 0, kGnn = 1, kPda = 2, kJpda = 3 };
inline constexpr std::array<std::string_view, 4> kAssociationMethodNames = {
    "perfect", "gnn", "pda", "jpda"};

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::kPerfect;
  // P_G: a detection is inside a track's gate when its normalised
  // innovation squared is below the chi-square(2) quantile -2 ln(1 - P_G).
  double gate_probability = 0.99;
  // A tentative track is confirmed after confirm_hits detections in its
  // first confirm_frames frames (M of N).
  int confirm_hits = 6;
  int confirm_frames = 6;
  // A confirmed track is deleted after this many frames in a row without
  // a detection (it coasts on its prediction until then).
  int delete_after_misses = 50;
  // Obstacle track slots beyond the scenario's obstacle count: room for
  // false tracks, so that one does not take a real object's place.
  int extra_tracks = 2;
  // OSPA (Schuhmacher et al. 2008) of the obstacle tracks: cut-off c and
  // order p.
  double ospa_cutoff_m = 100.0;
  double ospa_order = 2.0;

  bool enabled() const { return method != AssociationMethod::kPerfect; }
  // The gate's threshold on the normalised innovation squared.
  double GateThreshold() const;
  void DescribeFields(FieldVisitor& v);
  // The ranges, then confirm_hits <= confirm_frames.
  Status Validate() const;
};

}  // namespace avoidlab
