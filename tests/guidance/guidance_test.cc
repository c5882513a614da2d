#include "avoidlab/guidance/guidance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "avoidlab/guidance/collision_cone.h"

namespace avoidlab {
namespace {

UavState FlyingAlongX(double u) {
  UavState uav;
  uav.velocity = {u, 0.0, 0.0};
  return uav;
}

// ---------------------------------------------------------------- options

TEST(GuidanceOptions, DefaultsAreValid) {
  EXPECT_TRUE(GuidanceOptions().Validate().ok());
}

TEST(GuidanceOptions, OutOfRangeValueNamesTheKey) {
  struct Case {
    const char* key;
    void (*spoil)(GuidanceOptions&);
  };
  const Case cases[] = {
      {"guidance.n_g", [](GuidanceOptions& o) { o.n_g = -1.0; }},
      {"guidance.n_g", [](GuidanceOptions& o) { o.n_g = std::nan(""); }},
      {"guidance.k_max", [](GuidanceOptions& o) { o.k_max = 0.0; }},
      {"guidance.acceleration_limit",
       [](GuidanceOptions& o) { o.acceleration_limit = -20.0; }},
      {"guidance.coast_distance",
       [](GuidanceOptions& o) { o.coast_distance = -1.0; }},
      {"guidance.law",
       [](GuidanceOptions& o) { o.law = static_cast<GuidanceLawKind>(7); }},
      {"guidance.ngg_gain",
       [](GuidanceOptions& o) { o.ngg_gain = static_cast<NggGainKind>(-1); }},
  };
  for (const Case& c : cases) {
    GuidanceOptions o;
    c.spoil(o);
    const Status s = o.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_NE(s.reason().find(c.key), std::string::npos) << s.reason();
  }
}

// Collects the names of the tunable real fields.
class TunableCollector final : public FieldVisitor {
 public:
  void Section(std::string_view, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    fields(*this);
  }
  void Real(const RealField& field, double&) override {
    if (field.tunable.has_value()) tunable.emplace_back(field.name);
    all.emplace_back(field.name);
  }
  void Integer(const IntegerField& field, long long&) override {
    all.emplace_back(field.name);
  }
  void Boolean(const BooleanField& field, bool&) override {
    all.emplace_back(field.name);
  }
  void Choice(const ChoiceField& field, int&) override {
    all.emplace_back(field.name);
  }
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField&, std::vector<long long>&) override {}
  void RealList(const RealListField&, std::vector<double>&) override {}
  void BoundsTable(const BoundsTableField&, BoundsOverrides&) override {}
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  void TableList(const TableListField&, TableListAccess&) override {}
  std::vector<std::string> tunable;
  std::vector<std::string> all;
};

TEST(GuidanceOptions, GainsAreTheTunableFields) {
  GuidanceOptions o;
  TunableCollector c;
  o.DescribeFields(c);
  EXPECT_EQ(c.tunable,
            (std::vector<std::string>{"n_g", "k_max", "z_position",
                                      "z_velocity", "prerun_weave_acceleration",
                                      "prerun_weave_period"}));
  EXPECT_EQ(c.all, (std::vector<std::string>{
                       "law", "n_g", "k_max", "ngg_gain", "acceleration_limit",
                       "latch", "coast_distance", "relative_velocity",
                       "radius_margin", "z_position", "z_velocity", "priority",
                       "prerun_weave_acceleration", "prerun_weave_period"}));
}

// ------------------------------------------------------------ single steps

TEST(Guidance, AimsAtTheDestinationWhenNothingIsCritical) {
  Guidance g(GuidanceOptions{});
  g.Reset(2);
  const UavState uav = FlyingAlongX(10.0);
  // One obstacle well off the path, one behind the UAV.
  const std::array<ObstacleBelief, 2> obstacles = {
      ObstacleBelief{{200.0, 80.0, 0.0}, 20.0},
      ObstacleBelief{{-50.0, 0.0, 0.0}, 20.0}};
  const Eigen::Vector3d destination(600.0, 30.0, -10.0);
  const GuidanceDecision out = g.Step(uav, obstacles, destination);
  EXPECT_EQ(out.critical_obstacle, -1);
  EXPECT_EQ(out.side, 0);
  EXPECT_FALSE(out.coasting);
  EXPECT_EQ(out.aiming_point, destination);
  // DGG with k = min(8 / (600/10), 5) towards v* = 10*30/600, w* = -10*10/600.
  const double k = 8.0 / 60.0;
  EXPECT_NEAR(out.acceleration.y(), k * 0.5, 1e-12);
  EXPECT_NEAR(out.acceleration.z(), -k * (1.0 / 6.0), 1e-12);
  EXPECT_EQ(out.acceleration.x(), 0.0);
}

TEST(Guidance, AimsAtTheTangentOfTheCriticalObstacle) {
  Guidance g(GuidanceOptions{});
  g.Reset(1);
  UavState uav;
  uav.position = {10.0, -5.0, 3.0};
  uav.velocity = {12.0, 1.0, -0.5};
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{300.0, 5.0, 0.0}, 20.0}};
  const GuidanceDecision out =
      g.Step(uav, obstacles, Eigen::Vector3d(600.0, 0.0, 0.0));
  const CollisionCone cone = ComputeCollisionCone(
      obstacles[0].position - uav.position, uav.velocity, 20.0);
  ASSERT_TRUE(cone.critical());
  EXPECT_EQ(out.critical_obstacle, 0);
  EXPECT_DOUBLE_EQ(out.cone_a, cone.a);
  EXPECT_DOUBLE_EQ(out.cone_b, cone.b);
  const Eigen::Vector3d expected =
      uav.position + (cone.a > cone.b ? cone.r1 : cone.r2);
  EXPECT_EQ(out.side, cone.a > cone.b ? 1 : 2);
  EXPECT_LE((out.aiming_point - expected).norm(), 1e-9);
}

TEST(Guidance, PicksTheCriticalObstacleWithTheSmallerTimeToClosestApproach) {
  const UavState uav = FlyingAlongX(10.0);
  const ObstacleBelief near{{150.0, 3.0, 0.0}, 20.0};
  const ObstacleBelief far{{300.0, -3.0, 0.0}, 20.0};
  const ObstacleBelief off_path{{50.0, 60.0, 0.0}, 20.0};  // nearest, safe
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  for (bool swap : {false, true}) {
    Guidance g(GuidanceOptions{});
    g.Reset(3);
    const std::array<ObstacleBelief, 3> obstacles =
        swap ? std::array<ObstacleBelief, 3>{far, off_path, near}
             : std::array<ObstacleBelief, 3>{near, off_path, far};
    const GuidanceDecision out = g.Step(uav, obstacles, destination);
    EXPECT_EQ(out.critical_obstacle, swap ? 2 : 0);
    // The tangent of the near obstacle: about 150 m ahead.
    EXPECT_NEAR(out.aiming_point.x(), 150.0, 5.0);
  }
}

// Eight obstacles in a row ahead (scenario.obstacles = 8), in any order of
// the list: the nearest critical one is avoided, those passed or off the
// path never are.
TEST(Guidance, PicksTheFirstCriticalObstacleOfEightInARow) {
  const UavState uav = FlyingAlongX(10.0);
  const Eigen::Vector3d destination(900.0, 0.0, 0.0);
  std::vector<ObstacleBelief> row;
  row.push_back({{-40.0, 2.0, 0.0}, 20.0});   // passed
  row.push_back({{120.0, 80.0, 0.0}, 20.0});  // nearest ahead, off the path
  for (int i = 0; i < 6; ++i) {
    row.push_back({{200.0 + 65.0 * i, i % 2 ? 4.0 : -4.0, 0.0}, 20.0});
  }
  std::mt19937 shuffle(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> order(row.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), shuffle);
    std::vector<ObstacleBelief> listed;
    for (int i : order) listed.push_back(row[static_cast<std::size_t>(i)]);
    Guidance g(GuidanceOptions{});
    g.Reset(static_cast<int>(listed.size()));
    const GuidanceDecision out = g.Step(uav, listed, destination);
    ASSERT_GE(out.critical_obstacle, 0);
    EXPECT_EQ(order[static_cast<std::size_t>(out.critical_obstacle)], 2)
        << "trial " << trial;
    EXPECT_NEAR(out.aiming_point.x(), 200.0, 5.0);
  }
}

TEST(Guidance, PassedObstacleIsIgnored) {
  Guidance g(GuidanceOptions{});
  g.Reset(1);
  UavState uav = FlyingAlongX(10.0);
  uav.position = {310.0, 0.0, 0.0};
  // Still inside the 20 m sphere, but moving away from it.
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{300.0, 0.0, 0.0}, 20.0}};
  const GuidanceDecision out =
      g.Step(uav, obstacles, Eigen::Vector3d(600.0, 0.0, 0.0));
  EXPECT_EQ(out.critical_obstacle, -1);
}

TEST(Guidance, CoastsWhenTheAimingPointIsTooClose) {
  GuidanceOptions o;
  o.coast_distance = 1.0;
  Guidance g(o);
  g.Reset(0);
  UavState uav = FlyingAlongX(10.0);
  uav.velocity.y() = 3.0;
  for (double dx : {0.5, -5.0}) {
    const GuidanceDecision out = g.Step(uav, std::span<const ObstacleBelief>(),
                                        Eigen::Vector3d(dx, 2.0, 0.0));
    EXPECT_TRUE(out.coasting);
    EXPECT_EQ(out.acceleration, Eigen::Vector3d::Zero());
    EXPECT_EQ(out.unsaturated, Eigen::Vector3d::Zero());
  }
  const GuidanceDecision out = g.Step(uav, std::span<const ObstacleBelief>(),
                                      Eigen::Vector3d(1.5, 2.0, 0.0));
  EXPECT_FALSE(out.coasting);
  EXPECT_NE(out.acceleration, Eigen::Vector3d::Zero());
}

TEST(Guidance, SaturatesEachAxisAndKeepsAxZero) {
  for (GuidanceLawKind law : {GuidanceLawKind::kDgg, GuidanceLawKind::kNgg}) {
    GuidanceOptions o;
    o.law = law;
    o.acceleration_limit = 2.0;
    Guidance g(o);
    g.Reset(0);
    // Aim 45 degrees up-left and slightly down: large a_y, small a_z.
    const UavState uav = FlyingAlongX(20.0);
    const GuidanceDecision out = g.Step(uav, std::span<const ObstacleBelief>(),
                                        Eigen::Vector3d(10.0, 10.0, -0.05));
    EXPECT_TRUE(out.saturated);
    EXPECT_EQ(out.acceleration.x(), 0.0);
    EXPECT_EQ(out.unsaturated.x(), 0.0);
    EXPECT_GT(out.unsaturated.y(), 2.0);
    EXPECT_DOUBLE_EQ(out.acceleration.y(), 2.0);
    EXPECT_LT(out.unsaturated.z(), 0.0);
    EXPECT_GT(out.unsaturated.z(), -2.0);
    EXPECT_EQ(out.acceleration.z(), out.unsaturated.z());
  }
  Guidance g(GuidanceOptions{});
  const GuidanceDecision out =
      g.Step(FlyingAlongX(20.0), {}, Eigen::Vector3d(500.0, 1.0, 1.0));
  EXPECT_FALSE(out.saturated);
  EXPECT_EQ(out.acceleration, out.unsaturated);
}

TEST(Guidance, CorrelatedNggStepEqualsDggStep) {
  GuidanceOptions dgg;
  GuidanceOptions ngg;
  ngg.law = GuidanceLawKind::kNgg;
  ngg.ngg_gain = NggGainKind::kCorrelated;
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    UavState uav;
    uav.velocity = {12.5 + 7.5 * uniform(gen), 5.0 * uniform(gen),
                    5.0 * uniform(gen)};
    const std::array<ObstacleBelief, 1> obstacles = {
        ObstacleBelief{{300.0 + 100.0 * uniform(gen), 30.0 * uniform(gen),
                        30.0 * uniform(gen)},
                       20.0}};
    const Eigen::Vector3d destination(600.0, 50.0 * uniform(gen),
                                      50.0 * uniform(gen));
    Guidance a(dgg);
    Guidance b(ngg);
    const GuidanceDecision out_a = a.Step(uav, obstacles, destination);
    const GuidanceDecision out_b = b.Step(uav, obstacles, destination);
    EXPECT_EQ(out_a.critical_obstacle, out_b.critical_obstacle);
    EXPECT_NEAR((out_a.unsaturated - out_b.unsaturated).norm(), 0.0, 1e-12);
  }
}

TEST(Guidance, InsideTheSphereSteersAwaySideways) {
  Guidance g(GuidanceOptions{});
  g.Reset(1);
  UavState uav = FlyingAlongX(10.0);
  uav.velocity.y() = 1.0;  // leans to +y
  // Straight ahead, 5 m away, inside the 20 m sphere.
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{5.0, 0.0, 0.0}, 20.0}};
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  const GuidanceDecision out = g.Step(uav, obstacles, destination);
  EXPECT_EQ(out.critical_obstacle, 0);
  EXPECT_FALSE(out.coasting);
  const Eigen::Vector3d rho = out.aiming_point - uav.position;
  // Perpendicular to r (here along y, length d) plus a forward component
  // of d/4 so that the laws steer instead of coasting.
  EXPECT_NEAR(rho.x(), 5.0, 1e-12);
  EXPECT_NEAR(rho.y(), 20.0, 1e-12);
  EXPECT_GT(out.acceleration.y(), 0.0);  // away from the obstacle's axis
  // The previous side is kept after V has turned to lean the other way.
  uav.velocity.y() = -1.0;
  const GuidanceDecision again = g.Step(uav, obstacles, destination);
  EXPECT_EQ(again.critical_obstacle, 0);
  EXPECT_NEAR((again.aiming_point - uav.position).y(), 20.0, 1e-12);
  // Labels follow V: side 1 is the tangent on V's side of r.
  EXPECT_EQ(out.side, 1);
  EXPECT_EQ(again.side, 2);
  // A fresh guidance takes the side V leans to.
  Guidance fresh(GuidanceOptions{});
  EXPECT_NEAR(
      (fresh.Step(uav, obstacles, destination).aiming_point - uav.position).y(),
      -20.0, 1e-12);
}

TEST(Guidance, HeadOnPrefersTheDestinationSideOverThePreviousSide) {
  GuidanceOptions options;
  options.latch = false;  // without the latch the side is re-chosen each step
  Guidance g(options);
  g.Reset(1);
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{200.0, 0.0, 0.0}, 20.0}};
  UavState uav = FlyingAlongX(10.0);
  uav.velocity.y() = 0.1;  // first step: the +y tangent
  const Eigen::Vector3d destination(600.0, -40.0, 0.0);
  ASSERT_GT(g.Step(uav, obstacles, destination).aiming_point.y(), 0.0);
  uav.velocity.y() = 0.0;  // now exactly head-on
  EXPECT_LT(g.Step(uav, obstacles, destination).aiming_point.y(), 0.0);
  // Destination straight behind too: the previous side is kept.
  EXPECT_LT(
      g.Step(uav, obstacles, Eigen::Vector3d(600.0, 0.0, 0.0)).aiming_point.y(),
      0.0);
}

TEST(Guidance, HeadOnTakesTheTangentTowardsTheDestination) {
  for (double side : {1.0, -1.0}) {
    Guidance g(GuidanceOptions{});
    g.Reset(1);
    const UavState uav = FlyingAlongX(10.0);
    const std::array<ObstacleBelief, 1> obstacles = {
        ObstacleBelief{{200.0, 0.0, 0.0}, 20.0}};
    const Eigen::Vector3d destination(600.0, 0.0, side * 40.0);
    const GuidanceDecision out = g.Step(uav, obstacles, destination);
    EXPECT_EQ(out.critical_obstacle, 0);
    const Eigen::Vector3d rho = out.aiming_point - uav.position;
    // On the tangent circle: |rho| = sqrt(R^2 - d^2), on the destination side.
    EXPECT_NEAR(rho.norm(), std::sqrt(200.0 * 200.0 - 400.0), 1e-9);
    EXPECT_NEAR((rho - obstacles[0].position).norm(), 20.0, 1e-9);
    EXPECT_NEAR(rho.y(), 0.0, 1e-9);
    EXPECT_GT(side * rho.z(), 0.0);
  }
  // Destination straight behind the obstacle too: some tangent, not NaN.
  Guidance g(GuidanceOptions{});
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{200.0, 0.0, 0.0}, 20.0}};
  const GuidanceDecision out =
      g.Step(FlyingAlongX(10.0), obstacles, Eigen::Vector3d(600.0, 0.0, 0.0));
  EXPECT_EQ(out.critical_obstacle, 0);
  EXPECT_TRUE(out.acceleration.allFinite());
  EXPECT_NEAR((out.aiming_point - obstacles[0].position).norm(), 20.0, 1e-9);
}

TEST(Guidance, LatchKeepsTheSideUntilTheObstacleIsPassed) {
  GuidanceOptions o;
  o.latch = true;
  Guidance g(o);
  g.Reset(1);
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{200.0, 0.0, 0.0}, 20.0}};
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  UavState uav = FlyingAlongX(10.0);
  uav.velocity.y() = 0.2;  // leans to +y: tangent on +y
  const GuidanceDecision first = g.Step(uav, obstacles, destination);
  ASSERT_EQ(first.critical_obstacle, 0);
  EXPECT_GT(first.aiming_point.y(), 0.0);
  // V now points outside the cone (not critical by itself), yet the latch
  // keeps the +y tangent, recomputed from the new position.
  uav.position = {20.0, 5.0, 0.0};
  uav.velocity = {10.0, 2.0, 0.0};
  ASSERT_FALSE(ComputeCollisionCone(obstacles[0].position - uav.position,
                                    uav.velocity, 20.0)
                   .critical());
  const GuidanceDecision held = g.Step(uav, obstacles, destination);
  EXPECT_EQ(held.critical_obstacle, 0);
  EXPECT_GT(held.aiming_point.y(), 0.0);
  EXPECT_NEAR((held.aiming_point - obstacles[0].position).norm(), 20.0, 1e-9);
  EXPECT_NEAR((held.aiming_point - uav.position)
                  .dot(held.aiming_point - obstacles[0].position),
              0.0, 1e-9);
  // V leaning to the other side of r, critical again: the latch still keeps
  // the +y tangent where the paper's rule would take the -y one.
  uav.velocity = {10.0, -0.5, 0.0};
  const CollisionCone cone = ComputeCollisionCone(
      obstacles[0].position - uav.position, uav.velocity, 20.0);
  ASSERT_TRUE(cone.critical());
  ASSERT_LT(cone.r1.y() + uav.position.y(), 0.0);
  EXPECT_GT(g.Step(uav, obstacles, destination).aiming_point.y(), 0.0);
  uav.velocity = {10.0, 2.0, 0.0};
  // Without the latch the same state aims at the destination.
  Guidance free(GuidanceOptions{});
  EXPECT_EQ(free.Step(uav, obstacles, destination).critical_obstacle, -1);
  // Passed: released.
  uav.position = {205.0, 25.0, 0.0};
  const GuidanceDecision passed = g.Step(uav, obstacles, destination);
  EXPECT_EQ(passed.critical_obstacle, -1);
  EXPECT_EQ(passed.aiming_point, destination);
}

TEST(Guidance, LatchReleasesWhenTheDestinationLeavesTheCone) {
  GuidanceOptions o;
  o.latch = true;
  Guidance g(o);
  g.Reset(1);
  const std::array<ObstacleBelief, 1> obstacles = {
      ObstacleBelief{{200.0, 0.0, 0.0}, 20.0}};
  UavState uav = FlyingAlongX(10.0);
  uav.velocity.y() = 0.2;
  ASSERT_EQ(g.Step(uav, obstacles, Eigen::Vector3d(600.0, 0.0, 0.0))
                .critical_obstacle,
            0);
  // A destination far to the side (outside the cone), V no longer critical.
  uav.velocity.y() = 3.0;
  const GuidanceDecision out =
      g.Step(uav, obstacles, Eigen::Vector3d(600.0, 300.0, 0.0));
  EXPECT_EQ(out.critical_obstacle, -1);
}

TEST(Guidance, ResizesWhenTheObstacleCountChanges) {
  Guidance g(GuidanceOptions{});
  g.Reset(1);
  const std::array<ObstacleBelief, 2> obstacles = {
      ObstacleBelief{{100.0, 80.0, 0.0}, 20.0},
      ObstacleBelief{{200.0, 1.0, 0.0}, 20.0}};
  const GuidanceDecision out =
      g.Step(FlyingAlongX(10.0), obstacles, Eigen::Vector3d(600.0, 0.0, 0.0));
  EXPECT_EQ(out.critical_obstacle, 1);
}

// --------------------------------------------------------- closed loop

// Distance from p to the segment [a, b].
double SegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0.0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

struct Flight {
  double closest_approach = std::numeric_limits<double>::infinity();
  double destination_miss = std::numeric_limits<double>::infinity();
};

// Point-mass UAV with perfect knowledge of the obstacle and destination.
Flight Fly(const GuidanceOptions& options, const UavState& start,
           const ObstacleBelief& obstacle, const Eigen::Vector3d& destination) {
  constexpr double dt = 0.02;
  Guidance g(options);
  g.Reset(1);
  const std::array<ObstacleBelief, 1> obstacles = {obstacle};
  UavState uav = start;
  Flight f;
  for (int k = 0; k < 20000; ++k) {
    const GuidanceDecision out = g.Step(uav, obstacles, destination);
    const UavState next = PropagateUav(
        uav, LimitAcceleration(out.acceleration, options.acceleration_limit),
        dt);
    f.closest_approach = std::min(
        f.closest_approach,
        SegmentDistance(obstacle.position, uav.position, next.position));
    f.destination_miss =
        std::min(f.destination_miss,
                 SegmentDistance(destination, uav.position, next.position));
    uav = next;
    if ((destination - uav.position).dot(uav.velocity) < 0.0) break;
  }
  return f;
}

struct Band {
  double min_ratio = std::numeric_limits<double>::infinity();
  double max_ratio = 0.0;
  double max_miss = 0.0;
};

Band FlyRandomEncounters(const GuidanceOptions& options, unsigned seed,
                         int runs) {
  constexpr double d = 20.0;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Band band;
  for (int i = 0; i < runs; ++i) {
    UavState start;
    start.velocity = {5.0 + 15.0 * uniform(gen), -5.0 + 10.0 * uniform(gen),
                      -5.0 + 10.0 * uniform(gen)};
    const Eigen::Vector3d along = start.velocity.normalized();
    const Eigen::Vector3d e1 = along.unitOrthogonal();
    const Eigen::Vector3d e2 = along.cross(e1);
    const double angle = 2.0 * std::numbers::pi * uniform(gen);
    // Offset below d/2; the first run is exactly head-on.
    const double offset = i == 0 ? 0.0 : 0.5 * d * uniform(gen);
    const ObstacleBelief obstacle{
        (300.0 + 200.0 * uniform(gen)) * along +
            offset * (std::cos(angle) * e1 + std::sin(angle) * e2),
        d};
    const Eigen::Vector3d destination = 600.0 * along;
    const Flight f = Fly(options, start, obstacle, destination);
    EXPECT_GE(f.closest_approach, 0.97 * d) << "run " << i;
    EXPECT_LE(f.closest_approach, 1.1 * d) << "run " << i;
    EXPECT_LT(f.destination_miss, 10.0) << "run " << i;
    band.min_ratio = std::min(band.min_ratio, f.closest_approach / d);
    band.max_ratio = std::max(band.max_ratio, f.closest_approach / d);
    band.max_miss = std::max(band.max_miss, f.destination_miss);
  }
  return band;
}

TEST(GuidanceClosedLoop, PerfectKnowledgePassesOnTheSafetySphere) {
  for (GuidanceLawKind law : {GuidanceLawKind::kDgg, GuidanceLawKind::kNgg}) {
    for (bool latch : {false, true}) {
      GuidanceOptions o;
      o.law = law;
      o.latch = latch;
      const Band band = FlyRandomEncounters(o, 31, 40);
      std::printf("%s latch=%d: closest/d in [%.4f, %.4f], max miss %.3g m\n",
                  std::string(kGuidanceLawNames[static_cast<int>(law)]).c_str(),
                  latch, band.min_ratio, band.max_ratio, band.max_miss);
    }
  }
}

}  // namespace
}  // namespace avoidlab
