#pragma once

// The episode's moving truth: the obstacles of its own copy of the
// scenario advanced over every step by the world's object motion
// (plant/object_motion.h), their noise from Stream::kObjectMotion. Every
// reader of the truth during the episode -- the camera, guidance on the
// truth, the encounter's outcome, the observers -- reads that copy, so it
// sees the objects where they are at the step.

#include <Eigen/Core>
#include <vector>

#include "avoidlab/plant/object_motion.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {

class MovingObjects {
 public:
  MovingObjects(const ObjectMotionModel& model, const RandomStreams& streams,
                double dt, int obstacles)
      : model_(model), streams_(streams), dt_(dt) {
    before_.reserve(static_cast<std::size_t>(obstacles));
  }

  bool moves() const { return model_.moves(); }
  // Moves the obstacles of `world` from step k to k + 1; before() keeps
  // their positions at step k.
  void Advance(long long k, Scenario& world);
  const std::vector<Eigen::Vector3d>& before() const { return before_; }

 private:
  ObjectMotionModel model_;
  const RandomStreams& streams_;
  double dt_;
  std::vector<Eigen::Vector3d> before_;
};

}  // namespace avoidlab
