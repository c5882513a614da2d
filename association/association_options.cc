#include "avoidlab/association/association_options.h"

#include <fmt/format.h>

#include <cmath>

namespace avoidlab {

void AssociationOptions::DescribeFields(FieldVisitor& v) {
  EnumMember(v, "method", kAssociationMethodNames,
             "perfect: each object's bearing reaches its own track and false "
             "alarms are dropped (the paper); gnn: unlabelled detections, "
             "gated and assigned to the tracks by an optimal assignment "
             "(global nearest neighbour); pda: each track takes the "
             "probability-weighted combination of the detections in its gate "
             "(probabilistic data association, each track on its own); jpda: "
             "the same weights taken jointly over the tracks whose gates "
             "share detections (joint PDA; one track is pda). gnn, pda and "
             "jpda start tracks from unassigned detections (confirm_hits of "
             "confirm_frames) and delete them (delete_after_misses).",
             method);
  v.Real({"gate_probability", Open(0.0, 1.0), "",
          "P_G: the probability that a track's own detection falls inside "
          "its gate, d^2 < -2 ln(1 - P_G) on the normalised innovation "
          "squared of the bearing (chi-square with 2 degrees of freedom).",
          OnRequest(SearchLinear(0.9, 0.9999))},
         gate_probability);
  IntegerMember(v,
                {"confirm_hits", 1, 1000,
                 "M of the M-of-N track initiation: a tentative track is "
                 "confirmed when M of its first N frames hold a detection "
                 "inside its gate."},
                confirm_hits);
  IntegerMember(v,
                {"confirm_frames", 1, 1000,
                 "N of the M-of-N track initiation (confirm_hits <= "
                 "confirm_frames)."},
                confirm_frames);
  IntegerMember(v,
                {"delete_after_misses", 1, 1000000,
                 "A confirmed track is deleted after this many camera frames "
                 "in a row without a detection assigned to it; it coasts on "
                 "its prediction until then."},
                delete_after_misses);
  IntegerMember(v,
                {"extra_tracks", 0, 64,
                 "Obstacle tracks the tracker may hold beyond the scenario's "
                 "obstacle count (room for false tracks: a false track in "
                 "the last free slot would keep a real object untracked)."},
                extra_tracks);
  v.Real({"ospa_cutoff_m", Positive(), "m",
          "c of the OSPA distance between the obstacle tracks and the true "
          "obstacles (the most one missed or false track costs)."},
         ospa_cutoff_m);
  v.Real({"ospa_order", Closed(1.0, 10.0), "", "p of the OSPA distance."},
         ospa_order);
}

double AssociationOptions::GateThreshold() const {
  return -2.0 * std::log1p(-gate_probability);
}

Status AssociationOptions::Validate() const {
  if (Status s = CheckOptionFields(*this, "association"); !s.ok()) return s;
  if (confirm_hits > confirm_frames) {
    return Status::Error(
        fmt::format("association.confirm_hits = {} must be at most association."
                    "confirm_frames = {} (M of N with M <= N)",
                    confirm_hits, confirm_frames));
  }
  return Status::Ok();
}

}  // namespace avoidlab
