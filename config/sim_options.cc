#include "avoidlab/config/sim_options.h"

namespace avoidlab {

void SimOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"dt", OpenClosed(0.0, 600.0), "s",
          "Simulation, estimation and guidance time step (not given in the "
          "paper; 0.02; the bearings-only benchmark's scripted encounters "
          "step 60 s)."},
         dt);
  v.Real({"time_limit", Positive(), "s",
          "A run that has not passed its destination by then ends as a "
          "timeout."},
         time_limit);
  v.Real({"arrival_radius", NonNegative(), "m",
          "Inside this true distance of the destination the mission has "
          "arrived: tracks stop, the UAV coasts until it passes the "
          "destination (0 = estimate and steer to the end)."},
         arrival_radius);
  EnumMember(v, "belief", kBeliefSourceNames,
             "What guidance sees: estimated = the tracks' smoothed estimates "
             "(closed loop); truth = the true positions, no tracks run "
             "(guidance alone); truth_with_tracks = the true positions while "
             "every track still runs on the same bearings (open-loop "
             "estimator comparison on an identical trajectory).",
             belief);
  EnumMember(v, "on_track_failure", kTrackFailurePolicyNames,
             "fail_run: a numerical failure of any track fails the run (it "
             "counts as no success); freeze_track: that track keeps its last "
             "good estimate and stops, the flight goes on, and the failure is "
             "counted in runs.csv (track_failures).",
             on_track_failure);
}

void MonteCarloOptions::DescribeFields(FieldVisitor& v) {
  v.Integer({"runs", 1, 100000000, "Number of Monte Carlo runs (--runs)."},
            runs);
  v.Integer({"seed", 0, 9007199254740991LL,
             "Seed of all random streams; run i uses (seed, i) (--seed)."},
            seed);
  IntegerMember(v,
                {"threads", 0, 1024,
                 "Worker threads, 0 = all cores "
                 "(--threads)."},
                threads);
}

}  // namespace avoidlab
