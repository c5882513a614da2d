#pragma once

// The estimator registry: every estimator by name. An estimator registers,
// in its own source file, everything the rest of avoidlab needs of it: its
// name and a one-line description, its own options sections, the groups of
// shared beliefs it reads, the names of its native components, a factory,
// and its memory per track. The config
// (`estimator.obstacles`, `--estimator`), `avoidlab estimators`, the key
// table, the tuning space, the memory preflight and the manifests read it
// from here. The built-in estimators register the same way
// (estimators/registered/), before the first look-up; a program that links
// avoidlab registers its own before it runs a study (RunCommandLine takes
// them). Registration is not thread-safe: register before any study starts.

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/options_section.h"

namespace avoidlab {

// Labels of the components of Native().x with their units, one each, for
// the plots and the manifest: {"r [m]", "theta [rad]", "phi [rad]"}.
using NativeComponents = std::vector<std::string>;

// Memory one track of the estimator holds while it flies, for the memory
// preflight of a study: `bytes_per_bearing` for each bearing it keeps, at
// most `bearings_held` of them (0: every bearing of the run), plus
// `fixed_bytes` allocated when the track is made whatever the number of
// bearings (a particle filter's particles). `setting` names what bounds it,
// for the preflight's message ("estimator.smoother.window = 250").
struct TrackMemory {
  double bytes_per_bearing = 0.0;
  double bearings_held = 0.0;
  std::string setting = {};
  double fixed_bytes = 0.0;
};

using EstimatorFactory = std::function<std::unique_ptr<Estimator>(
    const EstimatorBeliefs& shared, const EstimatorSections& own)>;

struct EstimatorRegistration {
  std::string name = {};         // the config's name: lower case, digits, '_'
  std::string description = {};  // one line, for `avoidlab estimators`
  // Its own options, [estimator.<section>] each; a section another
  // estimator declares with the same struct type is shared with it.
  std::vector<OptionsSection> sections = {};
  // The groups of shared beliefs it reads (estimator_options.h,
  // SharedBelief): their tunables apply when a track runs it, and only
  // then. Empty: it reads none of them (only min_range).
  std::vector<SharedBelief> reads = {};
  // What its estimators carry (Estimator::state(), which they must agree
  // with): a still object's position, or a moving object's position and
  // velocity. The reports say which estimators assume a still world.
  EstimatedState state = EstimatedState::kPosition;
  // What the components of its Native().x are.
  NativeComponents native_components = {"native 0", "native 1", "native 2"};
  // A new estimator for one track, from the shared beliefs and the
  // config's values of its own sections (own.Get<MyOptions>(); only the
  // declared ones).
  EstimatorFactory make = {};
  // Its memory per track; empty: a fixed few hundred bytes.
  std::function<TrackMemory(const EstimatorSections& own)> memory = {};
  // Its tracks cannot fly on several threads at once: every call holds one
  // process-wide lock (a Python estimator holds the interpreter's), so more
  // threads only contend for it. A study that flies it runs on one worker
  // and says so (study/monte_carlo.h, StudyThreadCount).
  bool one_worker = false;

  bool Reads(SharedBelief group) const {
    return std::find(reads.begin(), reads.end(), group) != reads.end();
  }
};

// Adds an estimator. An error (nothing registered) when the name is taken,
// not a valid name, or the factory is empty; when one of its sections is
// named like a key of [estimator] or like a section another estimator
// declared with a different struct. The message names both parties.
Status RegisterEstimator(EstimatorRegistration registration);

// Every registered estimator, the built-in ones first.
std::span<const EstimatorRegistration> RegisteredEstimators();
// Their names in the same order (the choices of estimator.obstacles).
std::span<const std::string_view> RegisteredEstimatorNames();
// "spherical_ekf, cartesian_ekf, ..." for messages.
std::string RegisteredEstimatorList();
// Null when `name` is not registered.
const EstimatorRegistration* FindEstimator(std::string_view name);

// A registered options section and the estimators that read it.
struct RegisteredSection {
  OptionsSection section;
  std::vector<std::string> users;
};
std::span<const RegisteredSection> RegisteredSections();

// A new estimator `name` with `options` (null when `name` is not
// registered; the config's Validate reports that first).
std::unique_ptr<Estimator> MakeEstimator(std::string_view name,
                                         const EstimatorOptions& options);

}  // namespace avoidlab
