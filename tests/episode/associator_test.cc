// Data association on scripted detection sequences: M-of-N initiation,
// coasting and deletion, a false alarm's track, and the labels kept out of
// the choices (only the scoring reads them).

#include "avoidlab/episode/associator.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/track_bank.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {
namespace {

// One obstacle and the destination seen from a UAV that stays where it
// is; each frame the script says whether the obstacle is seen and where
// false alarms are.
class ScriptedAssociation : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.association.method = AssociationMethod::kGnn;
    config_.association.confirm_hits = 3;
    config_.association.confirm_frames = 4;
    config_.association.delete_after_misses = 5;
    const RandomStreams streams(1, 0);
    scenario_ = DrawScenario(config_.scenario, streams);
    bank_.emplace(config_, scenario_.range_guesses, ObjectNames(scenario_), 1,
                  0, ExtraTrackSlots(config_));
    associator_.emplace(config_, scenario_, *bank_);
    const Eigen::Vector2d b = BearingOf<double>(Eigen::Vector3d(
        scenario_.obstacles[0].position - scenario_.uav.position));
    obstacle_ = Bearing{b(0), b(1)};
    const Eigen::Vector2d d = BearingOf<double>(
        Eigen::Vector3d(scenario_.destination - scenario_.uav.position));
    destination_ = Bearing{d(0), d(1)};
  }

  // Frame k: the obstacle's bearing when `seen`, the destination's, and
  // the false alarms given.
  void Frame(bool seen, std::vector<Bearing> false_alarms = {}) {
    std::vector<std::optional<Sighting>> detections(2 + false_alarms.size());
    if (seen) detections[0] = Sighting{obstacle_, 0.01};
    detections[1] = Sighting{destination_, 0.01};
    for (std::size_t i = 0; i < false_alarms.size(); ++i) {
      detections[2 + i] = Sighting{false_alarms[i]};
    }
    assigned_.assign(static_cast<std::size_t>(bank_->size()), std::nullopt);
    associator_->Assign(k_, 0.02 * k_, scenario_.uav, *bank_, detections,
                        assigned_);
    ASSERT_TRUE(bank_->Step(k_, scenario_.uav, assigned_).ok());
    ++k_;
  }

  // The slots holding a track.
  int Tracks() const {
    int n = 0;
    for (int j = 0; j < bank_->size(); ++j) {
      n += j != scenario_.destination_index() && bank_->track(j).initialized();
    }
    return n;
  }

  Config config_;
  Scenario scenario_;
  std::optional<TrackBank> bank_;
  std::optional<Associator> associator_;
  Bearing obstacle_, destination_;
  std::vector<std::optional<Sighting>> assigned_;  // the last frame's
  long long k_ = 0;
};

TEST_F(ScriptedAssociation, ConfirmsAfterMOfNAndFollowsTheObject) {
  ASSERT_EQ(bank_->size(), 2 + config_.association.extra_tracks);
  EXPECT_EQ(bank_->slot_of(0), -1) << "slots start free";
  Frame(true);
  Frame(true);
  EXPECT_EQ(Tracks(), 0) << "two hits of three";
  Frame(true);
  EXPECT_EQ(Tracks(), 1);
  const int slot = bank_->slot_of(0);
  ASSERT_GE(slot, 0);
  EXPECT_TRUE(bank_->track(slot).initialized());
  EXPECT_TRUE(bank_->track(scenario_.destination_index()).initialized());
  const AssociationOutcome a = associator_->Outcome();
  EXPECT_EQ(a.frames, 3);
  EXPECT_EQ(a.false_tracks, 0);
  EXPECT_EQ(a.missed_objects, 0);
  EXPECT_DOUBLE_EQ(a.first_track_time, 0.04);
}

TEST_F(ScriptedAssociation, ThreeOfFourWithAGapConfirms) {
  Frame(true);
  Frame(false);
  Frame(true);
  Frame(true);  // hits at frames 0, 2, 3: 3 of the first 4
  EXPECT_EQ(Tracks(), 1);
}

TEST_F(ScriptedAssociation, ATentativeTrackThatCannotReachMIsDropped) {
  Frame(true);
  Frame(false);
  Frame(false);
  Frame(true);  // 2 of 4: dropped; this detection was its hit
  EXPECT_EQ(Tracks(), 0);
  Frame(true);  // a new tentative track: hits 4, 5, 6
  Frame(true);
  EXPECT_EQ(Tracks(), 0);
  Frame(true);
  EXPECT_EQ(Tracks(), 1);
  EXPECT_DOUBLE_EQ(associator_->Outcome().first_track_time, 0.12);
}

TEST_F(ScriptedAssociation, CoastsThroughMissesThenDeletes) {
  for (int i = 0; i < 3; ++i) Frame(true);
  const int slot = bank_->slot_of(0);
  ASSERT_GE(slot, 0);
  for (int i = 0; i < 4; ++i) Frame(false);
  EXPECT_TRUE(bank_->track(slot).initialized()) << "coasts through 4 misses";
  Frame(true);  // seen again: the misses start over
  for (int i = 0; i < 4; ++i) Frame(false);
  EXPECT_TRUE(bank_->track(slot).initialized());
  Frame(false);  // the fifth miss in a row
  EXPECT_FALSE(bank_->track(slot).initialized());
  EXPECT_EQ(bank_->slot_of(0), -1);
  EXPECT_EQ(associator_->Outcome().deleted_tracks, 1);
}

TEST_F(ScriptedAssociation, AFalseAlarmThatPersistsBecomesAFalseTrack) {
  // A false alarm 60 degrees away from the obstacle in each frame, the
  // obstacle unseen.
  const Bearing ghost{WrapAngle(obstacle_.azimuth + 1.0), obstacle_.elevation};
  for (int i = 0; i < 3; ++i) Frame(false, {ghost});
  EXPECT_EQ(Tracks(), 1);
  const AssociationOutcome a = associator_->Outcome();
  EXPECT_EQ(a.false_tracks, 1);
  EXPECT_EQ(a.false_alarms, 3);
  EXPECT_EQ(a.missed_objects, 1);
  EXPECT_TRUE(std::isnan(a.first_track_time));
  EXPECT_EQ(bank_->slot_of(0), -1) << "no track follows the obstacle";
}

TEST_F(ScriptedAssociation, TheTrackTakesItsObjectOverAFarFalseAlarm) {
  for (int i = 0; i < 3; ++i) Frame(true);
  const Bearing far{WrapAngle(obstacle_.azimuth + 1.0), obstacle_.elevation};
  for (int i = 0; i < 20; ++i) Frame(true, {far});
  const AssociationOutcome a = associator_->Outcome();
  // Every frame after confirmation gave the track its own detection.
  EXPECT_DOUBLE_EQ(a.correct_share, 1.0);
  EXPECT_EQ(a.swaps, 0);
}

TEST_F(ScriptedAssociation, PdaCombinesTheDetectionsInTheGate) {
  config_.association.method = AssociationMethod::kPda;
  config_.camera.detection_probability = 0.9;
  config_.camera.false_alarm_rate = 1.0;
  associator_.emplace(config_, scenario_, *bank_);
  for (int i = 0; i < 3; ++i) Frame(true);
  const int slot = bank_->slot_of(0);
  ASSERT_GE(slot, 0);
  // A false alarm a little to the right: the track's bearing lies between
  // the two, nearer its own (the false alarm is further from the
  // prediction, so lighter).
  const double offset = 0.05;
  const Bearing near{obstacle_.azimuth + offset, obstacle_.elevation};
  Frame(true, {near});
  const auto& taken = assigned_[static_cast<std::size_t>(slot)];
  ASSERT_TRUE(taken.has_value());
  const double shift = WrapAngle(taken->bearing.azimuth - obstacle_.azimuth);
  EXPECT_GT(shift, 0.0);
  EXPECT_LT(shift, 0.5 * offset);
  // No detection: the track coasts.
  Frame(false);
  EXPECT_FALSE(assigned_[static_cast<std::size_t>(slot)].has_value());
}

}  // namespace
}  // namespace avoidlab
