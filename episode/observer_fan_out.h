#pragma once

// Several episode observers as one (a trace and a bearing log of the same
// `avoidlab run`, a replay's trace and metrics): each event goes to every
// observer, in the order given.

#include <initializer_list>
#include <vector>

#include "avoidlab/episode/episode_step.h"

namespace avoidlab {

class ObserverFanOut final : public EpisodeObserver {
 public:
  // Null entries are left out; the observers must outlive the fan-out.
  ObserverFanOut(std::initializer_list<EpisodeObserver*> observers) {
    for (EpisodeObserver* o : observers) {
      if (o) observers_.push_back(o);
    }
  }

  void OnStart(const Scenario& scenario) override {
    for (EpisodeObserver* o : observers_) o->OnStart(scenario);
  }
  void OnStep(const EpisodeStep& step) override {
    for (EpisodeObserver* o : observers_) o->OnStep(step);
  }
  void OnEnd(const EpisodeResult& result) override {
    for (EpisodeObserver* o : observers_) o->OnEnd(result);
  }

 private:
  std::vector<EpisodeObserver*> observers_;
};

}  // namespace avoidlab
