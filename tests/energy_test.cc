// Energy layer: every term's incremental change equals a full recompute; hand-computed
// values; invariants; degenerate input; no allocation in local().
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "alloc_counter.h"
#include "energy/collision.h"
#include "energy/hoi.h"
#include "energy/human_2d.h"
#include "energy/model.h"
#include "energy/object_2d.h"
#include "energy/prior.h"
#include "energy/support.h"
#include "energy/evidence.h"
#include "term_check.h"

namespace holistic {
namespace {

using testing::expect_incremental_equals_full;
using testing::random_problem;

TEST(IncrementalEnergy, EveryTermMatchesFullRecomputeOnSmallScenes) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Problem P;
    SceneState S;
    random_problem(8, 3, seed, &P, &S);
    P.hoi_outlier_nats = seed <= 2 ? 4.5 : 0.0;  // robust and pure Gaussian interactions
    EnergyModel model(EnergyWeights{}, HoiPriors::builtin(),
                      seed % 2 ? Object2dShape::kRect : Object2dShape::kHull);
    expect_incremental_equals_full(model, P, S, 1500, seed * 7);
  }
}

TEST(IncrementalEnergy, EveryTermMatchesFullRecomputeOnACrowdedRoom) {
  // 60 objects: exercises the collision grid (many cells, entities spanning several).
  Problem P;
  SceneState S;
  random_problem(60, 4, 99, &P, &S);
  EnergyModel model;
  expect_incremental_equals_full(model, P, S, 3000, 5);
}

// A 1 m x 1 m x 0.75 m table on the floor and a 0.4 m cube on it, half over its edge and
// 0.1 m above the top: hand-computed energies.
struct TwoObjects {
  Problem P;
  SceneState S;
  TwoObjects() {
    P.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
    P.image_width = 640;
    P.image_height = 480;
    S.camera.set(P.K, 0, 0);
    S.layout.center = Vec3(0, 3, 0);
    S.layout.size = Vec3(4, 4, 2.8);  // floor at z = -1.4
    ObjectObservation o;
    o.size_mean_m = Vec3(1, 1, 0.75);
    o.size_std_m = Vec3(0.5, 0.5, 0.25);
    P.objects = {o, o};
    YawBox table{Vec3(0, 3, -1.4 + 0.375), Vec3(1, 1, 0.75), 0};
    YawBox cube{Vec3(0.5, 3, -1.4 + 0.75 + 0.1 + 0.2), Vec3(0.4, 0.4, 0.4), 0};
    S.objects = {table, cube};
    P.support = {{P.object_node(0), ParentKind::kFloor, -1}, {P.object_node(1), ParentKind::kObject, 0}};
  }
};

TEST(SupportTerm, HandComputedTwoObjectScene) {
  TwoObjects s;
  SupportTerm term;
  term.bind(s.P, s.S);
  // Table on the floor: 0. Cube: E_o = 1 - 0.5 (half its footprint over the table),
  // E_height = 0.1 m.
  EXPECT_NEAR(term.value(StateView(s.S)), 0.5 + 0.1, 1e-12);
  EXPECT_NEAR(term.local(StateView(s.S), s.P.object_node(0)), 0.6, 1e-12);  // as the parent
}

// A wall-supported box scores the mean distance of its two corners nearest a wall: a
// panel square to the wall at d scores d; turned by theta about its centre so that one
// corner touches, the other corner is w sin(theta) away and it scores half that.
TEST(SupportTerm, WallDistanceIsTheNearSidesNotOneCorners) {
  const YawBox room{Vec3(0, 3, 0), Vec3(4, 6, 2.8), 0};  // walls at x = +-2, y = 0 and 6
  const double w = 0.8, depth = 0.04, d = 0.1;
  const YawBox square{Vec3(0, 6 - d - depth / 2, 0.5), Vec3(w, depth, 0.6), 0};
  EXPECT_NEAR(distance_to_nearest_wall(square, room), d, 1e-12);
  const double theta = 0.2;
  YawBox turned = square;
  turned.yaw = theta;
  // Its corner reach toward +y is (w sin + depth cos) / 2 from the centre: put one on the wall.
  const double half_reach = 0.5 * (w * std::sin(theta) + depth * std::cos(theta));
  turned.center.y() = 6 - half_reach;
  EXPECT_NEAR(distance_to_nearest_wall(turned, room), 0.5 * w * std::sin(theta), 1e-12);
  // Through the wall counts as a distance too.
  YawBox through = square;
  through.center.y() += d + 0.05;
  EXPECT_NEAR(distance_to_nearest_wall(through, room), 0.05, 1e-12);
}

TEST(CollisionTerm, HandComputedOverlapAndOutside) {
  TwoObjects s;
  // Sink the cube 0.2 m into the table: overlap 0.2 (x) * 0.4 (y) * 0.1 (z) = 0.008 m^3.
  s.S.objects[1].center.z() = -1.4 + 0.75 + 0.2 - 0.1;
  // Move the table so 0.1 m of its width leaves the room through the +x wall at x = 2.
  s.S.objects[0].center.x() = 1.6;
  s.S.objects[1].center.x() = 1.6 + 0.5;
  CollisionTerm term;
  term.bind(s.P, s.S);
  const double table_outside = 0.1 * 1.0 * 0.75;
  const double cube_outside = 0.3 * 0.4 * 0.4;  // cube spans x 1.9 .. 2.3
  const double overlap = 0.2 * 0.4 * 0.1;      // table x up to 2.1
  EXPECT_NEAR(term.value(StateView(s.S)), table_outside + cube_outside + overlap, 1e-12);
  EXPECT_NEAR(term.pair_volume(StateView(s.S), 0, 1), overlap, 1e-12);
}

// An object the floor supports meets the floor through its support edge alone: sunk
// 0.1 m into the floor it has no volume outside the room; without that edge (or for the
// cube, whose parent is the table) the part below the floor counts.
TEST(CollisionTerm, TheFloorOnlyHoldsWhatItDoesNotSupport) {
  TwoObjects s;
  s.S.objects[0].center.z() -= 0.1;              // the table 0.1 m into the floor
  s.S.objects[1].center = Vec3(-1.0, 3, -1.4);   // the cube off the table, half into the floor
  CollisionTerm term;
  term.bind(s.P, s.S);
  const StateView view(s.S);
  EXPECT_EQ(term.outside_volume(view, 0), 0.0);
  EXPECT_NEAR(term.outside_volume(view, 1), 0.4 * 0.4 * 0.2, 1e-12);
  s.P.support = {{s.P.object_node(1), ParentKind::kObject, 0}};  // the table on nothing
  term.bind(s.P, s.S);
  EXPECT_NEAR(term.outside_volume(view, 0), 1.0 * 1.0 * 0.1, 1e-12);
}

TEST(CollisionTerm, ContainersAndInteractingPairsAreExempt) {
  TwoObjects s;
  s.S.objects[1].center = s.S.objects[0].center;  // cube inside the table
  s.P.objects[0].container = true;
  CollisionTerm term;
  term.bind(s.P, s.S);
  EXPECT_EQ(term.pair_volume(StateView(s.S), 0, 1), 0.0);
  s.P.objects[0].container = false;
  term.bind(s.P, s.S);
  EXPECT_NEAR(term.pair_volume(StateView(s.S), 0, 1), 0.4 * 0.4 * 0.4, 1e-12);
}

// The neighbour searches (a scan of stored bounds in small rooms, the grid in large
// ones, the sweep in value()) against every pair, on the state and on moved views.
TEST(CollisionTerm, NeighbourSearchesFindEveryOverlappingPair) {
  for (const int objects : {6, 20, 60, 120}) {
    Problem P;
    SceneState S;
    random_problem(objects, 4, 40 + objects, &P, &S);
    CollisionTerm term;
    term.bind(P, S);
    const int n = P.num_objects() + P.num_humans();
    auto all_pairs_local = [&](const StateView& v, int e) {
      double sum = term.outside_volume(v, e);
      for (int o = 0; o < n; ++o) sum += o == e ? 0.0 : term.pair_volume(v, e, o);
      return sum;
    };
    Rng rng(objects);
    NodeValue value;
    int overlapping = 0;
    for (int m = 0; m < 400; ++m) {
      const NodeId node = kFirstObjectNode + rng.index(n);
      const int e = P.is_object_node(node) ? P.object_index(node) : P.num_objects() + P.human_index(node);
      testing::random_value(P, S, node, rng, &value);
      const StateView before(S), after(S, P, node, value);
      ASSERT_NEAR(term.local(before, node), all_pairs_local(before, e), 1e-9) << objects << " " << m;
      ASSERT_NEAR(term.local(after, node), all_pairs_local(after, e), 1e-9) << objects << " " << m;
      overlapping += all_pairs_local(after, e) > term.outside_volume(after, e);
      double all = 0.0;
      for (int a = 0; a < n; ++a) {
        all += term.outside_volume(before, a);
        for (int b = a + 1; b < n; ++b) all += term.pair_volume(before, a, b);
      }
      ASSERT_NEAR(term.value(before), all, 1e-9 * std::max(1.0, all)) << objects << " " << m;
      if (m % 2) {
        testing::store_value(P, node, value, &S);
        term.commit(S, node);
      }
    }
    EXPECT_GT(overlapping, 40) << objects;
    // Small steps, as the sampler takes (a few centimetres, every one committed): the
    // grid-mode rooms answer these from their neighbour lists, which must follow the
    // drift. Against every pair again.
    for (int m = 0; m < 3000; ++m) {
      const NodeId node = kFirstObjectNode + rng.index(n);
      const int e = P.is_object_node(node) ? P.object_index(node) : P.num_objects() + P.human_index(node);
      if (P.is_object_node(node)) {
        value.box = S.objects[P.object_index(node)];
        value.box.center.head<2>() += 0.05 * Vec2(rng.normal(), rng.normal());
        value.box.size *= std::exp(0.03 * rng.normal());
      } else {
        value.human = S.humans[P.human_index(node)];
        value.human.pose.pelvis_in_world.head<2>() += 0.05 * Vec2(rng.normal(), rng.normal());
        value.human.update();
      }
      const StateView after(S, P, node, value);
      ASSERT_NEAR(term.local(after, node), all_pairs_local(after, e), 1e-9) << objects << " small step " << m;
      testing::store_value(P, node, value, &S);
      term.commit(S, node);
      ASSERT_NEAR(term.local(StateView(S), node), all_pairs_local(StateView(S), e), 1e-9) << objects << " " << m;
    }
  }
}

TEST(HumanVolume, PartsCoverTheBodyAndSoleIsOnTheFloor) {
  Rng rng(3);
  HumanPose p = testing::random_pose(rng, Vec3(0, 3, -0.45), false);
  p.scale = 1.0;
  const HumanGeometry g = HumanGeometry::from_pose(p);
  // The body boxes contain every joint but the arms'.
  for (int j : {kPelvis, kRightKnee, kLeftAnkle, kSpine, kThorax, kNeck, kHeadTop}) {
    bool inside = false;
    for (const YawBox& b : g.parts) inside = inside || b.contains(g.joints[j]);
    EXPECT_TRUE(inside) << joint_name(j);
  }
  EXPECT_NEAR(g.sole_z(), std::min(g.joints[kLeftAnkle].z(), g.joints[kRightAnkle].z()) - kAnkleHeightM, 1e-12);
  for (const YawBox& b : g.parts) EXPECT_GE(b.bottom_z(), g.bottom_z - 1e-12);
  EXPECT_GT(g.bound_radius, 0.1);
}

// A translated person is placed from the shape it kept: bit for bit the rebuilt geometry
// (joints, parts, bounds), and the joints are the pose's own joints_in_world.
TEST(HumanVolume, PlacingAKeptShapeIsBitForBitTheRebuild) {
  Rng rng(11);
  const auto same = [](const Vec3& a, const Vec3& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    HumanPose p = testing::random_pose(rng, Vec3(rng.normal(), 2 + rng.uniform() * 3, -1 + rng.normal() * 0.3),
                                       trial % 2 == 0);
    p.yaw = (rng.uniform() - 0.5) * 8.0;
    p.scale = 0.7 + 0.6 * rng.uniform();
    const HumanShape shape = HumanShape::of(p);
    ASSERT_TRUE(shape.fits(p));
    p.pelvis_in_world += Vec3(rng.normal(), rng.normal(), 0.1 * rng.normal());
    ASSERT_TRUE(shape.fits(p));
    const HumanGeometry rebuilt = HumanGeometry::from_pose(p);
    HumanGeometry placed;
    placed.pose = p;
    placed.place(shape);
    const Joints3 joints = p.joints_in_world();
    for (int j = 0; j < kNumJoints; ++j) {
      ASSERT_TRUE(same(placed.joints[j], rebuilt.joints[j])) << "trial " << trial << " joint " << j;
      ASSERT_TRUE(same(rebuilt.joints[j], joints[j])) << "trial " << trial << " joint " << j;
    }
    for (int k = 0; k < kNumBodyParts; ++k) {
      ASSERT_TRUE(same(placed.parts[k].center, rebuilt.parts[k].center)) << "trial " << trial << " part " << k;
      ASSERT_TRUE(same(placed.parts[k].size, rebuilt.parts[k].size)) << "trial " << trial << " part " << k;
      ASSERT_EQ(placed.parts[k].yaw, rebuilt.parts[k].yaw);
    }
    ASSERT_TRUE(same(placed.bound_center, rebuilt.bound_center));
    ASSERT_EQ(placed.bound_radius, rebuilt.bound_radius);
    ASSERT_EQ(placed.bottom_z, rebuilt.bottom_z);
    ASSERT_EQ(placed.top_z, rebuilt.top_z);
    // Turned or scaled, the shape no longer fits.
    HumanPose turned = p, grown = p;
    turned.yaw = std::nextafter(p.yaw, 10.0);
    grown.scale *= 1.01;
    EXPECT_FALSE(shape.fits(turned));
    EXPECT_FALSE(shape.fits(grown));
  }
  EXPECT_FALSE(HumanShape{}.fits(HumanPose{}));
}

TEST(HoiTerm, EnergyIsInvariantToTurningPersonAndObjectTogether) {
  const HoiPriors& priors = HoiPriors::builtin();
  Rng rng(11);
  for (int a = 0; a < kNumInteractions; ++a) {
    ASSERT_TRUE(priors.has(static_cast<Action>(a))) << action_name(a);
    const HoiPrior& prior = priors[static_cast<Action>(a)];
    HumanPose p = testing::random_pose(rng, Vec3(0.3, 2.5, -0.8), true);
    const HumanGeometry g = HumanGeometry::from_pose(p);
    const Vec3 object = prior.best_anchor(g.joints, p.yaw) + Vec3(0.05, -0.03, 0.02);
    const double e = prior.energy(g.joints, p.yaw, object);
    // Turn both about the pelvis by 1.1 rad.
    const double turn = 1.1, c = std::cos(turn), s = std::sin(turn);
    auto rot = [&](const Vec3& v) {
      const Vec3 d = v - p.pelvis_in_world;
      return Vec3(p.pelvis_in_world.x() + c * d.x() - s * d.y(), p.pelvis_in_world.y() + s * d.x() + c * d.y(), v.z());
    };
    HumanPose turned = p;
    turned.yaw += turn;
    const HumanGeometry gt = HumanGeometry::from_pose(turned);
    EXPECT_NEAR(prior.energy(gt.joints, turned.yaw, rot(object)), e, 1e-9) << action_name(a);
    // The mean offset is the minimum.
    EXPECT_LT(prior.energy(g.joints, p.yaw, prior.best_anchor(g.joints, p.yaw)), e + 1e-12);
    EXPECT_NEAR(prior.energy(g.joints, p.yaw, prior.best_anchor(g.joints, p.yaw)), prior.log_normalizer, 1e-9);
  }
}

TEST(HoiTerm, RobustFactorIsTheGaussianNearTheMeanAndFlatFarFromIt) {
  Problem P;
  SceneState S;
  random_problem(1, 1, 3, &P, &S);
  P.hoi = {{0, kSit, 0}};
  const HoiPrior& prior = HoiPriors::builtin()[kSit];
  const HumanGeometry& g = S.humans[0];
  const Vec3 best = prior.best_anchor(g.joints, g.pose.yaw);
  // sit: a diagonal covariance, vertical variance v (0.00492 m^2 in the shipped table), so
  // 0.06 m above the mean: m = 0.5 0.06^2 / v (0.37 nats); 1 m: 0.5 / v (102).
  const double v = prior.cov_m2(2, 2);
  ASSERT_EQ(prior.cov_m2(0, 2), 0.0);
  ASSERT_EQ(prior.cov_m2(1, 2), 0.0);
  for (auto [offset_m, m] : {std::pair{0.06, 0.5 * 0.0036 / v}, {1.0, 0.5 / v}}) {
    S.objects[0] = prior.placed_at_anchor(S.objects[0], best + Vec3(0, 0, offset_m), P.objects[0].seat_height_fraction,
                                          g.joints, g.pose.yaw);
    for (double c : {0.0, 4.5}) {
      P.hoi_outlier_nats = c;
      HoiTerm term;
      term.bind(P, S);
      const double expected =
          c == 0 ? m : -std::log(std::exp(-m) + std::exp(-c));  // -log(e^-m + e^-C), by hand
      EXPECT_NEAR(term.value(StateView(S)) - prior.log_normalizer, expected, 1e-9) << offset_m << " m, C " << c;
    }
  }
  // Far off, the robust factor is C above the minimum: a wrong edge no longer pulls.
  P.hoi_outlier_nats = 4.5;
  HoiTerm term;
  term.bind(P, S);
  EXPECT_NEAR(term.value(StateView(S)) - prior.log_normalizer, 4.5, 1e-12);
}

TEST(HoiPriors, SitMeasuresToTheSeatSoChairsAndStoolsOfAnyHeightFit) {
  const HoiPrior& sit = HoiPriors::builtin()[kSit];
  ASSERT_EQ(sit.anchor, HoiPrior::Anchor::kSeatFront);
  // A 0.85 m chair (seat at 0.45 / 0.85 of its height) and a 0.75 m bar stool (sat on at
  // its top), bottoms at z = -1.2: seats at -0.75 and -0.45 m.
  const YawBox chair{Vec3(1, 2, -1.2 + 0.425), Vec3(0.5, 0.5, 0.85), 0};
  const YawBox stool{Vec3(1, 2, -1.2 + 0.375), Vec3(0.4, 0.4, 0.75), 0};
  EXPECT_NEAR(sit.anchor_of(chair, 0.45 / 0.85).z(), -0.75, 1e-12);
  EXPECT_NEAR(sit.anchor_of(stool, 1.0).z(), -0.45, 1e-12);
  EXPECT_NEAR(sit.anchor_of(stool, 1.0).x(), 1.0, 1e-12);
  // A sitter facing yaw 0.7 (nearer +x than +y) faces the stool's +x side: its front is
  // 0.2 m along +x from the seat's middle.
  const Joints3 any_joints = HumanGeometry::from_pose(HumanPose{}).joints;
  EXPECT_NEAR((sit.anchor_for(stool, 1.0, any_joints, 0.7) - Vec3(1.2, 2, -0.45)).norm(), 0, 1e-12);
  // placed_at_anchor moves a box so that its anchor is the given point.
  const Vec3 target(3, -1, 0.2);
  EXPECT_NEAR((sit.anchor_for(sit.placed_at_anchor(stool, target, 1.0, any_joints, 0.7), 1.0, any_joints, 0.7) -
               target).norm(),
              0, 1e-12);
  // A person sitting on either at the prior's mean offset from its front (in the shipped
  // table the front 0.28 m ahead of and the seat 0.12 m below the pelvis, measured on
  // i3DB and pooled with anthropometry): the same (least) energy.
  for (auto [seat, f] : {std::pair{chair, 0.45 / 0.85}, {stool, 1.0}}) {
    HumanPose p;
    p.yaw = 0.7;
    const Vec3 seat_point = HoiPrior::seat_front(seat, sit.anchor_of(seat, f), p.yaw);
    const Vec3& d = sit.mean_m;  // person frame
    p.pelvis_in_world = seat_point - Vec3(std::cos(0.7) * d.x() - std::sin(0.7) * d.y(),
                                          std::sin(0.7) * d.x() + std::cos(0.7) * d.y(), d.z());
    const HumanGeometry g = HumanGeometry::from_pose(p);
    EXPECT_NEAR((sit.anchor_for(seat, f, g.joints, p.yaw) - seat_point).norm(), 0, 1e-12);
    EXPECT_NEAR(sit.energy(g.joints, p.yaw, seat_point), sit.log_normalizer, 1e-9);
  }
  // Anchors survive the JSON round trip ("seat", the middle, still reads); a bad one is
  // refused with its path.
  EXPECT_EQ(HoiPriors::from_json_text(HoiPriors::builtin().to_json_text())[kSit].anchor, HoiPrior::Anchor::kSeatFront);
  const HoiPriors middle = HoiPriors::from_json_text(R"({"actions": {"sit": {"key_joints": [0], "anchor": "seat",
      "mean_m": [0,0,0], "cov_m2": [[1,0,0],[0,1,0],[0,0,1]]}}})");
  EXPECT_EQ(middle[kSit].anchor, HoiPrior::Anchor::kSeat);
  EXPECT_EQ(HoiPriors::from_json_text(middle.to_json_text())[kSit].anchor, HoiPrior::Anchor::kSeat);
  EXPECT_NEAR((middle[kSit].anchor_for(stool, 1.0, any_joints, 0.7) - Vec3(1, 2, -0.45)).norm(), 0, 1e-12);
  try {
    HoiPriors::from_json_text(R"({"actions": {"sit": {"key_joints": [0], "anchor": "top", "mean_m": [0,0,0],
        "cov_m2": [[1,0,0],[0,1,0],[0,0,1]]}}})");
    ADD_FAILURE() << "an unknown anchor was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/actions/sit/anchor"), std::string::npos) << e.what();
  }
}

// Which side is a seat's front, by hand: of one place, the side nearest the facing; of
// several, the long side the sitter faces.
TEST(HoiPriors, SeatFrontIsTheSideTheSitterFaces) {
  const YawBox chair{Vec3(1, 2, 0), Vec3(0.5, 0.6, 0.8), 0};
  const Vec3 m(1, 2, -0.1);
  // Facing 0.3 rad: cos 0.955 > sin 0.296, so the +x side, 0.25 m out.
  EXPECT_NEAR((HoiPrior::seat_front(chair, m, 0.3) - Vec3(1.25, 2, -0.1)).norm(), 0, 1e-12);
  // Facing 2.0 rad (cos -0.416, sin 0.909): the +y side, 0.3 m out; facing pi: -x.
  EXPECT_NEAR((HoiPrior::seat_front(chair, m, 2.0) - Vec3(1, 2.3, -0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR((HoiPrior::seat_front(chair, m, M_PI) - Vec3(0.75, 2, -0.1)).norm(), 0, 1e-12);
  // A 2.2 x 0.9 m sofa turned 0.4 rad: facing 30 degrees off its -y normal, and even 80
  // degrees off it (nearly along the sofa), the front is the -y long side, 0.45 m out.
  const YawBox sofa{Vec3(1, 4, 0), Vec3(2.2, 0.9, 0.8), 0.4};
  const Vec3 minus_y(std::sin(0.4), -std::cos(0.4), 0);
  for (double off : {0.52, 1.40})
    EXPECT_NEAR((HoiPrior::seat_front(sofa, Vec3(1, 4, 0), 0.4 - M_PI / 2 + off) - (Vec3(1, 4, 0) + 0.45 * minus_y)).norm(),
                0, 1e-12)
        << off;
}

TEST(HoiPriors, ASofaSeatsItsSitterWhereverAlongItTheySit) {
  // Both seat anchors slide along the seat: the middle's (kSeat) and the front's.
  for (const HoiPrior::Anchor kind : {HoiPrior::Anchor::kSeat, HoiPrior::Anchor::kSeatFront}) {
    HoiPrior sit = HoiPriors::builtin()[kSit];
    sit.anchor = kind;
    // A 2.2 m sofa turned 0.4 rad (its long axis (cos 0.4, sin 0.4)), seat at its top, and a
    // 0.5 m chair: the sofa reaches 1.1 - 0.3 = 0.8 m either way from its middle, the
    // chair not at all.
    const YawBox sofa{Vec3(1, 4, -0.8), Vec3(2.2, 0.9, 0.8), 0.4};
    const YawBox chair{Vec3(1, 4, -0.8), Vec3(0.5, 0.55, 0.8), 0.4};
    Vec3 axis;
    EXPECT_NEAR(HoiPrior::seat_reach(sofa, &axis), 0.8, 1e-12);
    EXPECT_NEAR(axis.x(), std::cos(0.4), 1e-12);
    Vec3 chair_axis;
    EXPECT_EQ(HoiPrior::seat_reach(chair, &chair_axis), 0.0);
    // Seated at the prior's mean offset from a place 0.5 m along the seat, facing out of
    // the sofa (yaw 0.4 - pi/2): that place is the anchor, at the least energy.
    auto seated_at = [&](const Vec3& place, double yaw) {
      HumanPose p;
      p.yaw = yaw;
      const Vec3& d = sit.mean_m;
      p.pelvis_in_world = place - Vec3(std::cos(yaw) * d.x() - std::sin(yaw) * d.y(),
                                       std::sin(yaw) * d.x() + std::cos(yaw) * d.y(), d.z());
      return HumanGeometry::from_pose(p);
    };
    const double yaw = 0.4 - std::acos(-1.0) / 2;
    // The line the anchor slides on: through the seat's middle, or its front for a sitter
    // facing `y`.
    const Vec3 seat_middle = sit.anchor_of(sofa, 1.0);
    auto line = [&](const YawBox& box, double y) {
      const Vec3 m = sit.anchor_of(box, 1.0);
      return kind == HoiPrior::Anchor::kSeat ? m : HoiPrior::seat_front(box, m, y);
    };
    const Vec3 middle = line(sofa, yaw);
    const HumanGeometry end = seated_at(middle + 0.5 * axis, yaw);
    const Vec3 a = sit.anchor_for(sofa, 1.0, end.joints, yaw);
    EXPECT_NEAR((a - (middle + 0.5 * axis)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(sit.energy(end.joints, yaw, a), sit.log_normalizer, 1e-9);
    // Beyond the seat's reach the anchor stops at its end; a chair's is its middle.
    const HumanGeometry beyond = seated_at(middle + 1.5 * axis, yaw);
    EXPECT_NEAR((sit.anchor_for(sofa, 1.0, beyond.joints, yaw) - (middle + 0.8 * axis)).norm(), 0.0, 1e-9);
    EXPECT_NEAR((sit.anchor_for(chair, 1.0, end.joints, yaw) - line(chair, yaw)).norm(), 0.0, 1e-12);
    // The anchor is the least energy along the seat for any pose, also sitting askew: no
    // place on a fine scan of the seat scores lower.
    Rng rng(5);
    for (int trial = 0; trial < 200; ++trial) {
      const double y = rng.uniform(-3.2, 3.2);
      const HumanGeometry g = seated_at(seat_middle + rng.uniform(-1.5, 1.5) * axis +
                                            Vec3(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-0.1, 0.1)), y);
      const double best = sit.energy(g.joints, y, sit.anchor_for(sofa, 1.0, g.joints, y));
      for (double t = -0.8; t <= 0.8; t += 0.01) EXPECT_GE(sit.energy(g.joints, y, line(sofa, y) + t * axis), best - 1e-9);
    }
    // Centre-anchored priors are untouched.
    const HoiPrior& read = HoiPriors::builtin()[kRead];
    ASSERT_EQ(read.anchor, HoiPrior::Anchor::kCenter);
    EXPECT_EQ(read.anchor_for(sofa, 1.0, end.joints, yaw), sofa.center);
  }
}

// sit_at measures to the table top's edge nearest the sitter, by hand: a 1.6 x 0.8 x 0.75
// m table at the origin (top at z 0.375), turned 0.3 rad; a sitter facing it across its
// depth (yaw 0.3 + pi/2, so facing +y of the table) sits at its -y edge, whose places
// reach 0.8 - 0.3 = 0.5 m either way along it; a sitter facing along its length sits at
// an end, whose 0.8 m reach 0.4 - 0.3 = 0.1 m.
TEST(HoiPriors, SitAtMeasuresToTheTablesNearEdge) {
  const HoiPrior& at = HoiPriors::builtin()[kSitAt];
  ASSERT_EQ(at.anchor, HoiPrior::Anchor::kTableEdge);
  const YawBox table{Vec3(0, 0, 0), Vec3(1.6, 0.8, 0.75), 0.3};
  const Vec3 ex(std::cos(0.3), std::sin(0.3), 0), ey(-std::sin(0.3), std::cos(0.3), 0);
  Vec3 along;
  double reach;
  const Vec3 edge = HoiPrior::table_edge(table, 0.3 + M_PI / 2, &along, &reach);
  EXPECT_NEAR((edge - (Vec3(0, 0, 0.375) - 0.4 * ey)).norm(), 0, 1e-12);
  EXPECT_NEAR(std::abs(along.dot(ex)), 1.0, 1e-12);
  EXPECT_NEAR(reach, 0.5, 1e-12);
  const Vec3 end = HoiPrior::table_edge(table, 0.3 + M_PI, &along, &reach);
  EXPECT_NEAR((end - (Vec3(0, 0, 0.375) + 0.8 * ex)).norm(), 0, 1e-12);
  EXPECT_NEAR(reach, 0.1, 1e-12);
  // A sitter 0.3 m along the edge from its middle, at the prior's mean offset from the
  // edge there: that place is the anchor, at the least energy.
  HumanPose p;
  p.yaw = 0.3 + M_PI / 2;
  const Vec3 place = edge + 0.3 * ex;
  const Vec3& d = at.mean_m;
  p.pelvis_in_world = place - Vec3(std::cos(p.yaw) * d.x() - std::sin(p.yaw) * d.y(),
                                   std::sin(p.yaw) * d.x() + std::cos(p.yaw) * d.y(), d.z());
  const HumanGeometry g = HumanGeometry::from_pose(p);
  EXPECT_NEAR((at.anchor_for(table, 1.0, g.joints, p.yaw) - place).norm(), 0, 1e-9);
  EXPECT_NEAR(at.energy(g.joints, p.yaw, at.anchor_for(table, 1.0, g.joints, p.yaw)), at.log_normalizer, 1e-9);
  // A coffee table's top at knee height (0.4 m lower, same place) scores beyond the
  // robust factor's cap of 4.5 nats: phase 2 leaves it unmatched (inference_test).
  YawBox low = table;
  low.center.z() -= 0.4;
  EXPECT_GT(at.energy(g.joints, p.yaw, at.anchor_for(low, 1.0, g.joints, p.yaw)) - at.log_normalizer, 4.5);
}

// The body's seat drop (support) and the sit prior's height (interaction) are one fact.
// The binary carries data/hoi_priors.json as CBOR (cmake/EmbedData.cmake): the priors
// as the file has them, to the last digit of their full-precision text.
TEST(HoiPriors, TheBuiltInPriorsAreTheShippedFile) {
  std::ifstream in(std::string(HOLISTIC_SOURCE_DIR) + "/data/hoi_priors.json");
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(HoiPriors::builtin().to_json_text(), HoiPriors::from_json_text(text).to_json_text());
}

// The stature entry: absent means the template's size; present, a ratio in [0.5, 1.5]
// that sets the stature prior's mean (the prior term is 0 for a person of that size).
TEST(HoiPriors, StatureEntrySetsThePriorsSize) {
  const std::string actions = R"("actions": {"sit": {"key_joints": [0], "mean_m": [0, 0, 0],
      "cov_m2": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]}})";
  EXPECT_EQ(HoiPriors::from_json_text("{" + actions + "}").stature_ratio, 1.0);
  const HoiPriors p = HoiPriors::from_json_text(R"({"stature": {"leg_and_trunk_ratio": 0.9}, )" + actions + "}");
  EXPECT_EQ(p.stature_ratio, 0.9);
  EXPECT_EQ(HoiPriors::from_json_text(p.to_json_text()).stature_ratio, 0.9);
  for (const std::string bad : {R"({"stature": {"leg_and_trunk_ratio": 2.0}, )", R"({"stature": {}, )"}) {
    try {
      HoiPriors::from_json_text(bad + actions + "}");
      ADD_FAILURE() << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/stature/leg_and_trunk_ratio"), std::string::npos) << e.what();
    }
  }
  // The shipped table's, measured on i3DB: its people are smaller than the template.
  EXPECT_GT(HoiPriors::builtin().stature_ratio, 0.85);
  EXPECT_LT(HoiPriors::builtin().stature_ratio, 1.0);
}

TEST(HoiPriors, SitPriorHeightIsTheBodysSeatDrop) {
  const HoiPrior& sit = HoiPriors::builtin()[kSit];
  EXPECT_NEAR(-sit.mean_m.z(), kSeatDropM, 0.005);
}

TEST(HoiPriors, HandComputedGaussianEnergy) {
  HoiPrior p;
  p.key_joints = {kPelvis};
  p.mean_m = Vec3(0.1, 0, 0);
  p.cov_m2 = Vec3(0.01, 0.04, 0.09).asDiagonal();
  p.finalize();
  // Offset (0.2, 0.2, 0.3): Mahalanobis^2 = 1 + 1 + 1 = 3.
  const double log_norm = 0.5 * (3 * std::log(2 * M_PI) + std::log(0.01 * 0.04 * 0.09));
  EXPECT_NEAR(p.energy(Vec3(0.2, 0.2, 0.3)), 1.5 + log_norm, 1e-12);
  EXPECT_THROW(HoiPriors::from_json_text(R"({"actions": {"sit": {"key_joints": [0], "mean_m": [0,0],
      "cov_m2": [[1,0,0],[0,1,0],[0,0,1]]}}})"), std::runtime_error);
  EXPECT_THROW(HoiPriors::from_json_text(R"({"actions": {"sit": {"key_joints": [0], "mean_m": [0,0,0],
      "cov_m2": [[1,0,0],[0,-1,0],[0,0,1]]}}})"), std::runtime_error);
  // Round trip of the shipped priors.
  const HoiPriors again = HoiPriors::from_json_text(HoiPriors::builtin().to_json_text());
  EXPECT_NEAR(again[kSit].energy(Vec3(0.1, 0.1, -0.1)), HoiPriors::builtin()[kSit].energy(Vec3(0.1, 0.1, -0.1)), 1e-12);
}

TEST(Object2dTerm, PerfectFitScoresZeroAndBehindTheCameraScoresTwo) {
  TwoObjects s;
  ConvexPolygon hull;
  projected_hull(s.S.objects[0], s.S.camera.camera, &hull);
  s.P.objects[0].bbox2d = bounding_rect(hull);
  s.P.objects[1].bbox2d = Rect2{0, 0, 10, 10};
  s.S.objects[1].center = Vec3(0, -3, 0);  // behind the camera
  Object2dTerm rect_term;  // the default: the hull's bounding rectangle
  rect_term.bind(s.P, s.S);
  EXPECT_NEAR(rect_term.local(StateView(s.S), s.P.object_node(0)), 0.0, 1e-12);
  EXPECT_EQ(rect_term.local(StateView(s.S), s.P.object_node(1)), 2.0);  // 1 - GIoU at worst
  Object2dTerm hull_term(Object2dShape::kHull);
  hull_term.bind(s.P, s.S);
  // A box's hull is not its bounding rectangle; the IoU of the two is their area ratio.
  const double ratio = polygon_area(hull) / bounding_rect(hull).area();
  EXPECT_LT(ratio, 0.99);  // seen from above its front face, the hull cuts two corners
  EXPECT_NEAR(hull_term.local(StateView(s.S), s.P.object_node(0)), 1.0 - ratio, 1e-9);
  EXPECT_EQ(hull_term.local(StateView(s.S), s.P.object_node(1)), 1.0);
}

TEST(Human2dTerm, HandComputedPixelError) {
  Camera cam;
  cam.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  Joints3 joints = zero_joints();
  for (auto& j : joints) j = Vec3(0, 4, 0);  // all project to the principal point
  Keypoints2 kp;
  kp.uv.fill(Vec2(320, 240));
  kp.confidence.fill(0.0);
  kp.uv[0] = Vec2(323, 244);  // 5 px off, weight 1
  kp.confidence[0] = 1.0;
  kp.uv[1] = Vec2(320, 250);  // 10 px off, weight 0.5
  kp.confidence[1] = 0.5;
  EXPECT_NEAR(Human2dTerm::pixel_error(joints, cam, kp, 800), (5.0 + 0.5 * 10.0) / 1.5, 1e-12);
  joints[0] = Vec3(0, -1, 0);  // behind: counts as the penalty
  EXPECT_NEAR(Human2dTerm::pixel_error(joints, cam, kp, 800), (800 + 5.0) / 1.5, 1e-12);
}

TEST(Human2dTerm, PairedKernelIsBitForBitTheScalarOne) {
  // Random cameras (usual and general intrinsics) and people, some joints behind the
  // camera or missing, some of them NaN: the paired kernel must give exactly the
  // per-joint result.
  Rng rng(17);
  int behind = 0, missing = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Camera cam;
    const double f = rng.uniform(300, 1500);
    cam.K << f, rng.uniform(-2, 2), rng.uniform(200, 700), 0, f * rng.uniform(0.95, 1.05),
        rng.uniform(150, 500), 0, 0, 1;
    // A third of the cameras with a K of general shape (the kernel leaves out the
    // products of the usual shape's zeros and one).
    if (trial % 3 == 0) {
      cam.K *= rng.uniform(0.5, 2.0);
      cam.K(1, 0) = rng.uniform(-2, 2);
      cam.K(2, 1) = rng.uniform(-1e-3, 1e-3);
    }
    cam.cam_from_world = cam_from_world_from_pitch_roll(rng.uniform(-0.5, 0.3), rng.uniform(-0.2, 0.2));
    Joints3 joints = zero_joints();
    Keypoints2 kp;
    for (int j = 0; j < kNumJoints; ++j) {
      joints[j] = Vec3(rng.uniform(-3, 3), rng.uniform(-0.5, 8), rng.uniform(-1.5, 1.0));
      if (trial % 50 == 0 && j == 3) joints[j].x() = NAN;
      kp.uv[j] = Vec2(rng.uniform(0, 640), rng.uniform(0, 480));
      kp.confidence[j] = rng.uniform() < 0.15 ? 0.0 : rng.uniform(0.1, 1.0);
      Vec2 uv;
      behind += !cam.project(joints[j], &uv);
      missing += kp.confidence[j] == 0.0;
    }
    const double paired = Human2dTerm::pixel_error(joints, cam, kp, 800);
    const double plain = Human2dTerm::pixel_error_plain(joints, cam, kp, 800);
    if (std::isnan(plain)) {
      EXPECT_TRUE(std::isnan(paired)) << "trial " << trial;
    } else {
      ASSERT_EQ(paired, plain) << "trial " << trial;  // exact, not near
    }
  }
  EXPECT_GT(behind, 1000);  // the cases the near test decides are exercised
  EXPECT_GT(missing, 1000);
}

TEST(PriorTerm, TurnedBoxesAreNotPenalisedForSwappedWidthAndDepth) {
  const Vec3 mean(1.2, 0.6, 0.75), sd(0.2, 0.1, 0.1);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(0.6, 1.2, 0.75), mean, sd), 0.0, 1e-12);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.4, 0.6, 0.85), mean, sd), 0.5 * (1 + 1), 1e-12);
}

// The log-tailed form: (nu / 2) log(1 + z^2 / nu) per size, by hand; the Gaussian's z^2 / 2
// near the mean and at nu = 0; a log tail far out; turned boxes free as before.
TEST(PriorTerm, LogTailedSizeEnergyByHand) {
  const Vec3 mean(1.2, 0.6, 0.75), sd(0.2, 0.1, 0.1);
  // Height 2 spreads over: 2 log(1 + 4 / 4) = 2 log 2.
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.2, 0.6, 0.95), mean, sd, 4.0), 2.0 * std::log(2.0), 1e-12);
  // Width 1 and depth 3 spreads over (the straight assignment is the better one here).
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.4, 0.9, 0.75), mean, sd, 4.0),
              2.0 * (std::log(1.25) + std::log(1.0 + 9.0 / 4.0)), 1e-12);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(0.6, 1.2, 0.75), mean, sd, 4.0), 0.0, 1e-12);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(0.9, 1.4, 0.75), mean, sd, 4.0),
              PriorTerm::size_energy(Vec3(1.4, 0.9, 0.75), mean, sd, 4.0), 1e-12);
  EXPECT_EQ(PriorTerm::size_energy(Vec3(1.4, 0.9, 0.95), mean, sd, 0.0),
            PriorTerm::size_energy(Vec3(1.4, 0.9, 0.95), mean, sd));
  // 0.01 spreads: within 1e-8 of the Gaussian; 10 spreads: 2 log 26 = 6.5, not 50.
  const double g = PriorTerm::size_energy(Vec3(1.2, 0.6, 0.751), mean, sd);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.2, 0.6, 0.751), mean, sd, 4.0), g, 1e-8);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.2, 0.6, 1.75), mean, sd, 4.0), 2.0 * std::log(26.0), 1e-9);
  EXPECT_NEAR(PriorTerm::size_energy(Vec3(1.2, 0.6, 1.75), mean, sd), 50.0, 1e-9);
}

TEST(EvidenceTerm, HandComputedBoxPelvisAndCamera) {
  BoxEvidence e;
  e.box.center = Vec3(1, 3, -1);
  e.box.size = Vec3(1.0, 0.5, 0.8);
  e.center_std_m = Vec3(0.2, 0.4, 0.1);
  e.size_log_std = 0.1;
  YawBox b = e.box;
  EXPECT_NEAR(EvidenceTerm::box_energy(b, e), 0.0, 1e-12);
  b.center += Vec3(0.2, 0.4, 0.1);  // one standard deviation along each axis
  EXPECT_NEAR(EvidenceTerm::box_energy(b, e), 1.5, 1e-12);
  b.center = e.box.center;
  b.size = Vec3(0.5, 1.0, 0.8);  // turned a quarter: the same box
  EXPECT_NEAR(EvidenceTerm::box_energy(b, e), 0.0, 1e-12);
  b.size = Vec3(1.0, 0.5, 0.8 * std::exp(0.2));  // two standard deviations taller
  EXPECT_NEAR(EvidenceTerm::box_energy(b, e), 2.0, 1e-12);

  Problem P;
  SceneState S;
  random_problem(1, 1, 3, &P, &S);
  P.objects[0].box_evidence = {};  // none
  P.humans[0].pelvis_evidence.pelvis_in_world = S.humans[0].pose.pelvis_in_world - Vec3(0, 0.3, 0);
  P.humans[0].pelvis_evidence.std_m = Vec3(0.3, 0.3, 0.3);
  P.camera_evidence = {S.camera.pitch_rad + 0.05, S.camera.roll_rad, 0.05, -S.layout.bottom_z() + 0.3, 0.15};
  EvidenceTerm term;
  term.bind(P, S);
  // pelvis 1 sd off (0.5), pitch 1 sd off (0.5), height 2 sd off (2).
  EXPECT_NEAR(term.value(StateView(S)), 0.5 + 0.5 + 2.0, 1e-9);
  EXPECT_FALSE(term.reads(P.object_node(0)));
  EXPECT_TRUE(term.reads(kCameraNode));
  EXPECT_TRUE(term.reads(kLayoutNode));
}

TEST(EnergyModel, FiniteOnDegenerateStates) {
  Problem P;
  SceneState S;
  random_problem(6, 2, 4, &P, &S);
  S.objects[0].size = Vec3(0, 0, 0);       // zero-size box
  S.objects[1].center = Vec3(0, -2, -1);   // behind the camera
  S.objects[2].center = Vec3(0, 0, 0);     // at the optical centre
  S.humans[0].pose.pelvis_in_world = Vec3(0, -1, 0);
  S.humans[0].update();
  EnergyModel model;
  model.bind(P, S);
  const TermValues v = model.terms(StateView(S));
  for (int t = 0; t < kNumTerms; ++t) EXPECT_TRUE(std::isfinite(v[t])) << term_name(t);
  EXPECT_TRUE(std::isfinite(model.total(StateView(S))));
}

TEST(EnergyModel, DisabledTermsAreNeitherCountedNorRead) {
  Problem P;
  SceneState S;
  random_problem(6, 2, 4, &P, &S);
  EnergyModel model;
  model.set_enabled(kSupport, false);
  model.set_enabled(kCollision, false);
  model.bind(P, S);
  const TermValues v = model.terms(StateView(S));
  double expected = 0.0;
  for (int t : {kHoi, kObjects2d, kHumans2d, kPrior, kEvidence}) expected += model.weights()[t] * v[t];
  EXPECT_NEAR(model.total(StateView(S)), expected, 1e-9);
  EXPECT_GT(v[kCollision], 0.0);  // the scene does collide; the model just ignores it
}

TEST(EnergyModel, LocalEvaluationAllocatesNothing) {
  Problem P;
  SceneState S;
  random_problem(20, 3, 8, &P, &S);
  EnergyModel model;
  model.bind(P, S);
  Rng rng(1);
  NodeValue v;
  double sink = 0;
  const long before = g_allocs.load();
  for (int m = 0; m < 2000; ++m) {
    const NodeId node = rng.index(P.num_nodes());
    testing::random_value(P, S, node, rng, &v);
    sink += model.local(StateView(S, P, node, v), node) - model.local(StateView(S), node);
    testing::store_value(P, node, v, &S);
    model.commit(S, node);
  }
  EXPECT_EQ(g_allocs.load(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

// local() of the bound state reuses factor values until commit(); a copy of the state (a
// different object, never cached) must give the very same numbers after any sequence of
// committed moves.
TEST(EnergyModel, CachedLocalOfTheBoundStateEqualsAFreshEvaluation) {
  Problem P;
  SceneState S;
  random_problem(12, 3, 5, &P, &S);
  EnergyModel model;
  model.bind(P, S);
  Rng rng(9);
  NodeValue v;
  for (int m = 0; m < 1500; ++m) {
    for (NodeId k = 0; k < P.num_nodes(); k += 1 + m % 3) model.local(StateView(S), k);
    const NodeId node = rng.index(P.num_nodes());
    testing::random_value(P, S, node, rng, &v);
    testing::store_value(P, node, v, &S);
    model.commit(S, node);
    const SceneState copy = S;
    for (NodeId k = 0; k < P.num_nodes(); ++k) {
      ASSERT_EQ(model.local(StateView(S), k), model.local(StateView(copy), k)) << m << " " << k;
    }
  }
}

TEST(EnergyWeights, ValidateRejectsNegativeAndNaN) {
  EnergyWeights w;
  std::string why;
  EXPECT_TRUE(w.validate(&why));
  w.hoi = -1;
  EXPECT_FALSE(w.validate(&why));
  EXPECT_NE(why.find("hoi"), std::string::npos);
  w.hoi = NAN;
  EXPECT_FALSE(w.validate(&why));
}

}  // namespace
}  // namespace holistic

namespace holistic {
namespace {

TEST(Object2dTerm, RectShortcutEqualsTheHullsBoundingRectangle) {
  Rng rng(21);
  Camera cam;
  cam.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(-0.3, 0.05);
  int straddling = 0;
  for (int k = 0; k < 3000; ++k) {
    YawBox b{Vec3(rng.uniform(-3, 3), rng.uniform(-1, 6), rng.uniform(-1.5, 1)),
             Vec3(rng.uniform(0.05, 2), rng.uniform(0.05, 2), rng.uniform(0.05, 2)), rng.uniform(-3, 3)};
    const Rect2 det{rng.uniform(0, 300), rng.uniform(0, 200), rng.uniform(320, 640), rng.uniform(240, 480)};
    ConvexPolygon hull;
    projected_hull(b, cam, &hull);
    const double expected = hull.empty() ? 0.0 : rect_iou(bounding_rect(hull), det);
    ASSERT_NEAR(projected_iou(b, cam, det, Object2dShape::kRect), expected, 1e-9) << k;
    for (const Vec3& c : b.corners()) straddling += (cam.to_cam(c).z() < Camera::kNearM) ? 1 : 0;
  }
  EXPECT_GT(straddling, 100);  // the clipped path was exercised too
}

}  // namespace
}  // namespace holistic
