#include "avoidlab/episode/moving_objects.h"

namespace avoidlab {

void MovingObjects::Advance(long long k, Scenario& world) {
  before_.clear();
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    Obstacle& o = world.obstacles[i];
    before_.push_back(o.position);
    model_.Advance(dt_, ObjectMotionNormals(streams_, static_cast<int>(i), k),
                   o.position, o.velocity);
  }
}

}  // namespace avoidlab
