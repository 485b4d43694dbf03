// Inference layer: moves are exactly reversible; support and interaction choices; the
// four phases pull a perturbed scene back toward its truth; top-down sampling; the two
// ablations; reproducibility; no allocation per proposal.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.h"
#include "energy/model.h"
#include "inference/convert.h"
#include "inference/infer.h"
#include "inference/moves.h"
#include "inference/relations.h"
#include "inference/sampler.h"
#include "scene/io.h"
#include "synth/builder.h"
#include "term_check.h"

namespace holistic {
namespace {

struct Errors {
  double object_center_m = 0, joint_m = 0;
};

Errors errors(const Scene& est, const Scene& truth) {
  Errors e;
  int n = 0;
  for (const SceneObject& t : truth.objects) {
    const int i = est.find_object(t.id);
    if (i < 0 || !t.box3d) continue;
    e.object_center_m += (est.objects[i].box3d->center - t.box3d->center).norm();
    ++n;
  }
  e.object_center_m /= std::max(n, 1);
  int m = 0;
  for (const SceneHuman& t : truth.humans) {
    const int j = est.find_human(t.id);
    const Joints3 a = est.humans[j].pose->joints_in_world(), b = t.pose->joints_in_world();
    for (int k = 0; k < kNumJoints; ++k) e.joint_m += (a[k] - b[k]).norm();
    m += kNumJoints;
  }
  e.joint_m /= std::max(m, 1);
  return e;
}

TEST(Moves, EveryDynamicIsUndoneByItsReverse) {
  Problem P;
  SceneState S;
  testing::random_problem(5, 2, 3, &P, &S);
  InferOptions options;
  options.camera_move_probability = 0.1;
  options.layout_move_probability = 0.2;
  Rng rng(5);
  for (int k = 0; k < 3000; ++k) {
    const Move m = draw_move(P, options, 1.0, rng);
    NodeValue start, v;
    load_node(S, P, m.node, &start);
    v = start;
    apply_move(P, m, +1.0, &v);
    apply_move(P, m, -1.0, &v);
    NodeValue twice = start, plus = start;
    apply_move(P, m, +2.0, &twice);
    apply_move(P, m, +1.0, &plus);
    apply_move(P, m, +1.0, &plus);
    if (m.node == kCameraNode) {
      EXPECT_NEAR(v.camera.pitch_rad, start.camera.pitch_rad, 1e-12);
      EXPECT_NEAR(v.camera.roll_rad, start.camera.roll_rad, 1e-12);
    } else if (P.is_human_node(m.node)) {
      for (int j = 0; j < kNumJoints; ++j) {
        ASSERT_LT((v.human.joints[j] - start.human.joints[j]).norm(), 1e-9);
        ASSERT_LT((twice.human.joints[j] - plus.human.joints[j]).norm(), 1e-9);
      }
    } else {
      ASSERT_LT((v.box.center - start.box.center).norm(), 1e-9);
      ASSERT_LT((v.box.size - start.box.size).norm(), 1e-9);
      ASSERT_NEAR(v.box.yaw, start.box.yaw, 1e-12);
      ASSERT_LT((twice.box.center - plus.box.center).norm(), 1e-9);
    }
  }
}

TEST(Relations, SupportChoosesTheDeskForTheLaptopAndTheFloorForChairs) {
  const Scene truth = make_office_scene();
  ConvertedScene c = to_problem(truth, CategoryTable::builtin());
  c.problem.support.clear();
  choose_support(c.state, InferOptions{}, CategoryTable::builtin(), &c.problem);
  for (const SupportEdge& e : c.problem.support) {
    if (!c.problem.is_object_node(e.child)) continue;
    const std::string& id = truth.objects[c.problem.object_index(e.child)].id;
    if (id == "laptop1") {
      ASSERT_EQ(e.parent, ParentKind::kObject);
      EXPECT_EQ(truth.objects[e.parent_object].id, "desk1");
    } else {
      EXPECT_EQ(e.parent, ParentKind::kFloor) << id;
    }
  }
}

// The slide scales a node about the camera: its image does not move.
TEST(Moves, SlideKeepsTheProjection) {
  Problem P;
  SceneState S;
  testing::random_problem(5, 2, 7, &P, &S);
  const Camera& cam = S.camera.camera;
  for (NodeId n : P.movable) {
    Move m;
    m.node = n;
    m.dynamic = Dynamic::kSlide;
    m.step = 0.3;
    NodeValue v;
    load_node(S, P, n, &v);
    const NodeValue start = v;
    apply_move(P, m, +1.0, &v);
    if (P.is_object_node(n)) {
      EXPECT_NEAR(v.box.center.norm(), std::exp(0.3) * start.box.center.norm(), 1e-9);
      const auto a = start.box.corners(), b = v.box.corners();
      for (int k = 0; k < 8; ++k) {
        Vec2 pa, pb;
        if (!cam.project(a[k], &pa) || !cam.project(b[k], &pb)) continue;
        EXPECT_LT((pa - pb).norm(), 1e-7);
      }
    } else {
      for (int j = 0; j < kNumJoints; ++j) {
        Vec2 pa, pb;
        if (!cam.project(start.human.joints[j], &pa) || !cam.project(v.human.joints[j], &pb)) continue;
        EXPECT_LT((pa - pb).norm(), 1e-7);
      }
    }
  }
}

// The global tilt turns the camera and every node with it: the centres' and pelvises'
// pixels stay where they were, the camera's angle changes by the step.
TEST(Moves, TiltKeepsEveryCentreOnItsRay) {
  Problem P;
  SceneState S;
  testing::random_problem(6, 2, 11, &P, &S);
  for (bool roll : {false, true}) {
    SceneState T = S;
    tilt_scene(S, roll, 0.05, &T);
    EXPECT_NEAR(T.camera.pitch_rad - S.camera.pitch_rad, roll ? 0.0 : 0.05, 1e-12);
    EXPECT_NEAR(T.camera.roll_rad - S.camera.roll_rad, roll ? 0.05 : 0.0, 1e-12);
    auto same_pixel = [&](const Vec3& a, const Vec3& b) {
      Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();
      ASSERT_EQ(S.camera.camera.project(a, &pa), T.camera.camera.project(b, &pb));
      if (S.camera.camera.project(a, &pa)) {
        EXPECT_LT((pa - pb).norm(), 1e-7);
      }
    };
    for (size_t i = 0; i < S.objects.size(); ++i) same_pixel(S.objects[i].center, T.objects[i].center);
    for (size_t j = 0; j < S.humans.size(); ++j)
      same_pixel(S.humans[j].pose.pelvis_in_world, T.humans[j].pose.pelvis_in_world);
  }
}

// A laptop whose rough depth puts it about half as far from the camera, over 0.3 m above the desk,
// is offered the desk where a slide would rest it, chooses it over the
// floor, and settling slides it onto the desk without moving its image.
TEST(Relations, SupportIsChosenAlongTheRayAndSettled) {
  const Scene truth = make_office_scene();
  ConvertedScene c = to_problem(truth, CategoryTable::builtin());
  const int laptop = truth.find_object("laptop1"), desk = truth.find_object("desk1");
  ASSERT_GE(laptop, 0);
  ASSERT_GE(desk, 0);
  YawBox& box = c.state.objects[laptop];
  const YawBox true_box = box;
  const double k = 0.52;
  box = slid(box, k);
  EXPECT_GT(box.bottom_z() - true_box.bottom_z(), 0.3);
  EXPECT_NEAR(slide_factor_to(box, true_box.bottom_z()), 1.0 / k, 1e-12);
  c.problem.support.clear();
  c.problem.hoi.clear();
  InferOptions options;
  choose_support(c.state, options, CategoryTable::builtin(), &c.problem);
  bool on_desk = false;
  for (const SupportEdge& e : c.problem.support)
    if (e.child == c.problem.object_node(laptop))
      on_desk = e.parent == ParentKind::kObject && e.parent_object == desk;
  ASSERT_TRUE(on_desk);
  EnergyModel model(options.weights);
  model.bind(c.problem, c.state);
  const double before = model.total(StateView(c.state));
  EXPECT_GE(settle_on_supports(c.problem, options, model, &c.state), 1);
  EXPECT_LT(model.total(StateView(c.state)), before);
  EXPECT_LT((c.state.objects[laptop].center - true_box.center).norm(), 1e-9);
}

// Two boxes each resting on the other from different slides would be a support cycle;
// one of them goes to the floor instead.
TEST(Relations, SupportGraphStaysAcyclic) {
  for (int seed = 1; seed <= 30; ++seed) {
    const Scene init = perturb_scene(make_random_scene(12, 1, seed), {});
    ConvertedScene c = to_problem(init, CategoryTable::builtin());
    choose_support(c.state, InferOptions{}, CategoryTable::builtin(), &c.problem);
    std::vector<int> parent(c.problem.num_objects(), -1);
    for (const SupportEdge& e : c.problem.support)
      if (c.problem.is_object_node(e.child) && e.parent == ParentKind::kObject)
        parent[c.problem.object_index(e.child)] = e.parent_object;
    for (int i = 0; i < c.problem.num_objects(); ++i) {
      int node = i, steps = 0;
      while (node >= 0 && steps <= c.problem.num_objects()) node = parent[node], ++steps;
      EXPECT_LT(node, 0) << "support cycle through object " << i << " (seed " << seed << ")";
    }
  }
}

TEST(Relations, Phase2BindsTheSitterToTheChairUnderItNotTheFartherOne) {
  const Scene truth = make_office_scene();  // chair1 under h1, chair2 1.5 m away
  PerturbOptions p;
  p.seed = 3;
  const Scene init = perturb_scene(truth, p);
  ConvertedScene c = to_problem(init, CategoryTable::builtin());
  const int matched = match_interactions(c.state, InferOptions{}, HoiPriors::builtin(),
                                         CategoryTable::builtin(), 0, &c.problem);
  EXPECT_GE(matched, 2);
  bool sit_found = false;
  for (const HoiEdge& e : c.problem.hoi) {
    if (e.action != kSit) continue;
    sit_found = true;
    EXPECT_EQ(init.objects[e.object].id, "chair1");
  }
  EXPECT_TRUE(sit_found);
}

// A seat is near its sitter when the prior's point lies over its footprint, not only near
// its anchor: the anchor is the middle of the side the sitter faces, which on a 2 m square
// bed sat on in its middle, facing along it, lies 1 m to the side (beyond the 1 m match
// radius once the seat's height differs), and which a start from 2D with the seat's yaw
// wrong puts as far off.
TEST(Relations, ASitterInTheMiddleOfABigBedIsMatchedToIt) {
  Scene s = make_office_scene();
  SceneObject& seat = s.objects[1];
  ASSERT_EQ(seat.id, "chair1");
  const HumanPose& pose = *s.humans[0].pose;
  seat.label = "bed";
  YawBox& b = *seat.box3d;
  const double bottom = b.bottom_z();
  b.size = Vec3(2.0, 2.0, 0.5);
  b.center = Vec3(pose.pelvis_in_world.x(), pose.pelvis_in_world.y(), bottom + 0.25);
  b.yaw = pose.yaw;
  s.hoi.clear();
  ConvertedScene c = to_problem(s, CategoryTable::builtin());
  const HoiPrior& sit = HoiPriors::builtin()[kSit];
  const HumanGeometry& g = c.state.humans[0];
  const int bed = 1;
  const Vec3 anchor = sit.anchor_for(c.state.objects[bed], c.problem.objects[bed].seat_height_fraction, g.joints, g.pose.yaw);
  ASSERT_GT((anchor - sit.best_anchor(g.joints, g.pose.yaw)).norm(), InferOptions{}.hoi_match_radius_m);
  match_interactions(c.state, InferOptions{}, HoiPriors::builtin(), CategoryTable::builtin(), 0, &c.problem);
  int sit_edges = 0;
  for (const HoiEdge& e : c.problem.hoi)
    if (e.action == kSit) {
      ++sit_edges;
      EXPECT_EQ(e.object, bed);
    }
  EXPECT_EQ(sit_edges, 1);
}

// The office's sitter at a coffee table instead of the desk: its top 0.35 m lower, at knee
// height. A table one cannot sit at is left unmatched (its edge would score beyond the
// robust factor's cap), and top-down sampling makes no desk inside it.
TEST(Relations, NoSitAtEdgeToACoffeeTableAndNoDeskMadeInsideIt) {
  for (const bool low : {false, true}) {
    Scene s = make_office_scene();
    SceneObject& desk = s.objects[0];
    ASSERT_EQ(desk.id, "desk1");
    if (low) {
      desk.label = "coffee_table";
      desk.box3d->size.z() -= 0.35;
      desk.box3d->center.z() -= 0.175;
    }
    s.hoi.clear();
    ConvertedScene c = to_problem(s, CategoryTable::builtin());
    match_interactions(c.state, InferOptions{}, HoiPriors::builtin(), CategoryTable::builtin(), 0, &c.problem);
    int at_edges = 0;
    for (const HoiEdge& e : c.problem.hoi) at_edges += e.action == kSitAt;
    EXPECT_EQ(at_edges, low ? 0 : 1) << (low ? "coffee table" : "desk");
    if (!low) continue;
    const int objects = c.problem.num_objects();
    const std::vector<TopDownObject> made =
        sample_top_down(InferOptions{}, HoiPriors::builtin(), CategoryTable::builtin(), &c.state, &c.problem);
    for (const TopDownObject& t : made) EXPECT_NE(t.action, kSitAt) << "a table was made inside the coffee table";
    EXPECT_EQ(c.problem.num_objects(), objects + static_cast<int>(made.size()));
  }
}

// Someone standing at a chair, labelled `sit` as they are about to (i3DB labels such
// frames so), cannot be sitting: the sampler keeps a person's posture, so a sit edge
// could only drag them onto the seat. Neither matching nor top-down sampling makes one;
// the same person's other interactions still match.
TEST(Relations, AStandingPersonLabelledSitGetsNoSeat) {
  const Scene office = make_office_scene({.with_standing_person = true});
  Scene s = office;
  SceneHuman& h1 = s.humans[0];
  const SceneHuman& stander = office.humans[1];
  h1.pose->joint_local = stander.pose->joint_local;
  h1.pose->pelvis_in_world.z() = stander.pose->pelvis_in_world.z();
  s.hoi.clear();
  s.support.clear();
  for (const bool standing : {false, true}) {
    Scene input = standing ? s : office;
    input.hoi.clear();
    ConvertedScene c = to_problem(input, CategoryTable::builtin());
    match_interactions(c.state, InferOptions{}, HoiPriors::builtin(), CategoryTable::builtin(), 0, &c.problem);
    int sit_edges = 0, laptop_edges = 0;
    for (const HoiEdge& e : c.problem.hoi) {
      if (e.human != 0) continue;
      sit_edges += e.action == kSit;
      laptop_edges += e.action == kUseLaptop;
    }
    EXPECT_EQ(sit_edges, standing ? 0 : 1) << (standing ? "standing" : "sitting");
    EXPECT_EQ(laptop_edges, 1) << (standing ? "standing" : "sitting");
    if (!standing) continue;
    const int objects = c.problem.num_objects();
    for (const TopDownObject& t : sample_top_down(InferOptions{}, HoiPriors::builtin(), CategoryTable::builtin(),
                                                  &c.state, &c.problem))
      EXPECT_FALSE(t.human == 0 && t.action == kSit) << "a seat was made at a standing pelvis";
    EXPECT_GE(c.problem.num_objects(), objects);
  }
}

TEST(Infer, PullsAPerturbedOfficeSceneTowardItsTruth) {
  const Scene truth = make_office_scene({.with_standing_person = true});
  double before_obj = 0, after_obj = 0, before_joint = 0, after_joint = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PerturbOptions p;
    p.seed = seed;
    const Scene init = perturb_scene(truth, p);
    InferOptions o;
    o.seed = seed;
    const InferResult r = infer(init, o);
    const Errors b = errors(init, truth), a = errors(r.scene, truth);
    before_obj += b.object_center_m;
    after_obj += a.object_center_m;
    before_joint += b.joint_m;
    after_joint += a.joint_m;
    EXPECT_LT(r.report.total_after, r.report.total_before);
  }
  std::cout << "object centre error " << before_obj / 4 << " -> " << after_obj / 4
            << " m, joint error " << before_joint / 4 << " -> " << after_joint / 4 << " m\n";
  // Measured 0.196 -> 0.044 m and 0.140 -> 0.028 m (seeds 1-4): errors shrink by
  // well over half.
  EXPECT_LT(after_obj, 0.5 * before_obj);
  EXPECT_LT(after_joint, 0.5 * before_joint);
}

TEST(Infer, Phase4CreatesAChairUnderASitterWhenNoneWasDetected) {
  Scene truth = make_office_scene({.with_second_chair = false});
  // The detector missed the chair.
  const YawBox chair = *truth.objects[truth.find_object("chair1")].box3d;
  truth.objects.erase(truth.objects.begin() + truth.find_object("chair1"));
  truth.support.clear();
  truth.hoi.clear();
  const Scene init = perturb_scene(truth, {});
  const InferResult r = infer(init, InferOptions{});
  int created = 0;
  for (const SceneObject& o : r.scene.objects) {
    if (o.source != "top_down") continue;
    ++created;
    if (o.label != "chair") continue;
    EXPECT_LT((o.box3d->center - chair.center).head<2>().norm(), 0.35);
    EXPECT_NEAR(o.box3d->bottom_z(), chair.bottom_z(), 0.15);
    bool sits_on_it = false;
    for (const HoiRelation& h : r.scene.hoi) sits_on_it = sits_on_it || (h.action == "sit" && h.object == o.id);
    EXPECT_TRUE(sits_on_it);
  }
  EXPECT_EQ(created, 1);
  // Without interactions nothing is sampled top-down.
  InferOptions no_hoi;
  no_hoi.use_hoi = false;
  for (const SceneObject& o : infer(init, no_hoi).scene.objects) EXPECT_NE(o.source, "top_down");
}

TEST(Infer, AblationsSwitchTheirTermsOff) {
  const Scene init = perturb_scene(make_office_scene(), {});
  InferOptions no_hoi;
  no_hoi.use_hoi = false;
  const InferResult a = infer(init, no_hoi);
  EXPECT_TRUE(a.scene.hoi.empty());
  EXPECT_EQ(a.report.terms_after[kHoi], 0.0);

  InferOptions no_phys;
  no_phys.use_physics = false;
  const InferResult b = infer(init, no_phys);
  const EnergyWeights& w = no_phys.weights;
  double expected = 0;
  for (int t : {kHoi, kObjects2d, kHumans2d, kPrior, kEvidence}) expected += w[t] * b.report.terms_after[t];
  EXPECT_NEAR(b.report.total_after, expected, 1e-9);
  // The full model pays physics the ablation ignores.
  const InferResult full = infer(init, InferOptions{});
  EXPECT_LT(full.report.terms_after[kSupport] + full.report.terms_after[kCollision],
            b.report.terms_after[kSupport] + b.report.terms_after[kCollision]);
}

TEST(Infer, SameSeedGivesByteIdenticalOutput) {
  const Scene init = perturb_scene(make_office_scene({.with_standing_person = true}), {});
  InferOptions o;
  o.seed = 42;
  const std::string a = scene_to_json(infer(init, o).scene).dump(2);
  const std::string b = scene_to_json(infer(init, o).scene).dump(2);
  EXPECT_EQ(a, b);
  o.seed = 43;
  EXPECT_NE(scene_to_json(infer(init, o).scene).dump(2), a);
}

TEST(Infer, SceneWithoutA3DStateIsRejectedWithItsPath) {
  Scene s = make_office_scene();
  s.objects[1].box3d.reset();
  try {
    infer(s, InferOptions{});
    FAIL() << "expected SceneNotReady";
  } catch (const SceneNotReady& e) {
    EXPECT_NE(std::string(e.what()).find("/objects/1/box3d"), std::string::npos) << e.what();
  }
}

TEST(Sampler, ProposalsAllocateNothing) {
  const Scene init = perturb_scene(make_random_scene(20, 2, 4), {});
  ConvertedScene c = to_problem(init, CategoryTable::builtin());
  InferOptions o;
  choose_support(c.state, o, CategoryTable::builtin(), &c.problem);
  EnergyModel model(o.weights);
  model.bind(c.problem, c.state);
  Rng rng(1);
  Sampler sampler(c.problem, model, &c.state, o, &rng);
  const long before = g_allocs.load();
  sampler.run(o.phase1, 0, 5000, 1);
  EXPECT_EQ(g_allocs.load(), before);
  EXPECT_GT(sampler.stats().accepted, 0);
  // Its running energy matches a full recompute.
  const double running = sampler.energy();
  EXPECT_NEAR(running, model.total(StateView(c.state)), 1e-6 * std::max(1.0, std::abs(running)));
}

TEST(Options, ValidateAndConfigFiles) {
  InferOptions o;
  std::string why;
  EXPECT_TRUE(o.validate(&why)) << why;
  o.downhill_probability = 0.4;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_NE(why.find("downhill_probability"), std::string::npos);
  o = InferOptions{};
  o.phase1.t_end = 5.0;
  EXPECT_FALSE(o.validate(&why));
  o = InferOptions{};
  o.update_from_json(nlohmann::json::parse(R"({"seed": 9, "weights": {"hoi": 2.5}, "phase3": {"iterations": 10}})"));
  EXPECT_EQ(o.seed, 9u);
  EXPECT_EQ(o.weights.hoi, 2.5);
  EXPECT_EQ(o.phase3.iterations, 10);
  EXPECT_THROW(o.update_from_json(nlohmann::json::parse(R"({"wieghts": {"hoi": 1}})")), std::runtime_error);
  EXPECT_THROW(o.update_from_json(nlohmann::json::parse(R"({"weights": {"hoi": "x"}})")), std::runtime_error);
  // Round trip.
  InferOptions back;
  back.update_from_json(o.to_json());
  EXPECT_EQ(back.to_json(), o.to_json());
}

}  // namespace
// Counts in a config are whole numbers within the documented bound; each violation is an
// InputError naming the file and the option's JSON path.
InputError config_error(const std::string& text) {
  InferOptions o;
  try {
    o.update_from_config_text(text, "cfg.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError("", "", "");
}

TEST(Options, ConfigCountsAreWholeAndBounded) {
  InferOptions o;
  o.update_from_config_text(R"({"phase1": {"iterations": 10.0}, "support_reselect_every": 0, "seed": 7.0})", "cfg.json");
  EXPECT_EQ(o.phase1.iterations, 10);
  EXPECT_EQ(o.support_reselect_every, 0);
  EXPECT_EQ(o.seed, 7u);
  o.update_from_config_text(R"({"phase4": {"iterations": 10000000}})", "cfg.json");
  EXPECT_EQ(o.phase4.iterations, kMaxIterations);

  InputError e = config_error(R"({"phase1": {"iterations": 10.7}})");
  EXPECT_EQ(e.file(), "cfg.json");
  EXPECT_EQ(e.json_path(), "/phase1/iterations");
  EXPECT_NE(e.reason().find("whole number"), std::string::npos) << e.what();
  e = config_error(R"({"phase1": {"iterations": 1e12}})");
  EXPECT_EQ(e.json_path(), "/phase1/iterations");
  EXPECT_NE(e.reason().find("at most 10000000"), std::string::npos) << e.what();
  e = config_error(R"({"phase3": {"iterations": 10000001}})");
  EXPECT_EQ(e.json_path(), "/phase3/iterations");
  e = config_error(R"({"phase3": {"iterations": 18446744073709551615}})");
  EXPECT_EQ(e.json_path(), "/phase3/iterations");
  e = config_error(R"({"phase4": {"iterations": -5}})");
  EXPECT_EQ(e.json_path(), "/phase4/iterations");
  EXPECT_NE(e.reason().find(">= 0"), std::string::npos) << e.what();
  e = config_error(R"({"support_reselect_every": -1.0})");
  EXPECT_EQ(e.json_path(), "/support_reselect_every");
  e = config_error(R"({"phase1": {"iterations": "8000"}})");
  EXPECT_EQ(e.json_path(), "/phase1/iterations");
  e = config_error(R"({"seed": -1})");
  EXPECT_EQ(e.json_path(), "/seed");
  e = config_error(R"({"seed": 1.5})");
  EXPECT_EQ(e.json_path(), "/seed");
  e = config_error(R"({"seed": 1e300})");
  EXPECT_EQ(e.json_path(), "/seed");
  e = config_error(R"({"weights": {"hoi": true}})");
  EXPECT_EQ(e.json_path(), "/weights/hoi");
  e = config_error(R"({"wieghts": {"hoi": 1}})");
  EXPECT_EQ(e.json_path(), "/wieghts/hoi");
  EXPECT_NE(e.reason().find("unknown option"), std::string::npos);
  e = config_error("[1]");
  EXPECT_NE(e.reason().find("must be a JSON object"), std::string::npos);
}

// A config is parsed as a scene document is: duplicate keys, deep nesting and syntax
// errors are refused with the path or position.
TEST(Options, ConfigParsedWithTheDocumentLimits) {
  InputError e = config_error(R"({"seed": 1, "seed": 2})");
  EXPECT_EQ(e.json_path(), "/seed");
  EXPECT_NE(e.reason().find("duplicate key"), std::string::npos);
  e = config_error(R"({"phase1": {"iterations": 1, "iterations": 2}})");
  EXPECT_EQ(e.json_path(), "/phase1/iterations");
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "{\"a\": ";
  e = config_error(deep + "1" + std::string(100000, '}'));
  EXPECT_NE(e.reason().find("nested deeper than 64"), std::string::npos) << e.what();
  e = config_error("{\"seed\": 1");
  EXPECT_NE(e.reason().find("line 1"), std::string::npos) << e.what();
}

TEST(Options, ValidateNamesTheJsonPath) {
  InferOptions o;
  std::string why;
  o.weights.hoi = -1;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_EQ(why.rfind("/weights/hoi: ", 0), 0u) << why;
  o = InferOptions{};
  o.phase1.iterations = -1;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_EQ(why.rfind("/phase1/iterations: ", 0), 0u) << why;
}

}  // namespace holistic
