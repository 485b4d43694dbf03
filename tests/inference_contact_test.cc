// The final contact step (inference/contact.h, rest_on_supports): after it every object
// with a floor or object parent touches it unless that takes a box out of its image, an
// unsupported object falls onto the box below it, and an object in a person's hands stays
// where it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "energy/model.h"
#include "energy/object_2d.h"
#include "inference/convert.h"
#include "inference/contact.h"
#include "inference/infer.h"
#include "synth/builder.h"

namespace holistic {
namespace {

// Largest |bottom - parent top| over the object edges on the floor or an object (m).
double worst_gap(const Problem& p, const SceneState& s) {
  double worst = 0;
  for (const SupportEdge& e : p.support) {
    if (!p.is_object_node(e.child) || e.parent == ParentKind::kWall) continue;
    const double top = e.parent == ParentKind::kFloor ? s.layout.bottom_z() : s.objects[e.parent_object].top_z();
    worst = std::max(worst, std::abs(s.objects[p.object_index(e.child)].bottom_z() - top));
  }
  return worst;
}

const SupportEdge* edge_of(const Problem& p, int object) {
  for (const SupportEdge& e : p.support)
    if (e.child == p.object_node(object)) return &e;
  return nullptr;
}

struct Office {
  ConvertedScene c;
  int laptop = -1, desk = -1, chair = -1;
};

Office office() {
  const Scene truth = make_office_scene();
  Office o{to_problem(truth, CategoryTable::builtin())};
  o.laptop = truth.find_object("laptop1");
  o.desk = truth.find_object("desk1");
  o.chair = truth.find_object("chair1");
  return o;
}

TEST(Contact, FloatingAndSunkObjectsEndOnTheirParents) {
  Office o = office();
  ASSERT_GE(o.laptop, 0);
  ASSERT_GE(o.chair, 0);
  EXPECT_LT(worst_gap(o.c.problem, o.c.state), 1e-9);  // the truth rests
  o.c.state.objects[o.laptop].center.z() += 0.08;       // floats over the desk
  o.c.state.objects[o.chair].center.z() -= 0.05;        // sunk into the floor
  ASSERT_NEAR(worst_gap(o.c.problem, o.c.state), 0.08, 1e-9);
  const InferOptions options;
  EnergyModel model(options.weights);
  model.bind(o.c.problem, o.c.state);
  const ContactReport r = rest_on_supports(options, model, &o.c.problem, &o.c.state);
  EXPECT_LT(worst_gap(o.c.problem, o.c.state), 0.005);
  EXPECT_GE(r.moved, 2);
  EXPECT_EQ(r.supports_added, 0);
  EXPECT_GT(r.max_shift_m, 0.04);
  // The model was told of every move: its cached total equals a fresh one's.
  EnergyModel fresh(options.weights);
  fresh.bind(o.c.problem, o.c.state);
  EXPECT_NEAR(model.total(StateView(o.c.state)), fresh.total(StateView(o.c.state)), 1e-9);
}

TEST(Contact, AnUnsupportedObjectFallsOntoTheBoxBelowIt) {
  Office o = office();
  std::erase_if(o.c.problem.support, [&](const SupportEdge& e) { return e.child == o.c.problem.object_node(o.laptop); });
  o.c.problem.hoi.clear();  // nobody holds it
  o.c.state.objects[o.laptop].center.z() += 0.12;
  const InferOptions options;
  EnergyModel model(options.weights);
  model.bind(o.c.problem, o.c.state);
  const ContactReport r = rest_on_supports(options, model, &o.c.problem, &o.c.state);
  EXPECT_EQ(r.supports_added, 1);
  const SupportEdge* e = edge_of(o.c.problem, o.laptop);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->parent, ParentKind::kObject);
  EXPECT_EQ(e->parent_object, o.desk);
  EXPECT_NEAR(o.c.state.objects[o.laptop].bottom_z(), o.c.state.objects[o.desk].top_z(), 0.005);
}

TEST(Contact, AHeldObjectStaysInTheHands) {
  Office o = office();
  std::erase_if(o.c.problem.support, [&](const SupportEdge& e) { return e.child == o.c.problem.object_node(o.laptop); });
  o.c.problem.hoi = {HoiEdge{0, kHold, o.laptop}};
  o.c.state.objects[o.laptop].center.z() += 0.3;
  const YawBox before = o.c.state.objects[o.laptop];
  const InferOptions options;
  EnergyModel model(options.weights);
  model.bind(o.c.problem, o.c.state);
  const ContactReport r = rest_on_supports(options, model, &o.c.problem, &o.c.state);
  EXPECT_EQ(r.supports_added, 0);
  EXPECT_EQ(edge_of(o.c.problem, o.laptop), nullptr);
  EXPECT_EQ(o.c.state.objects[o.laptop].center, before.center);
}

// A parent whose top the box could reach only by a move that leaves an image (a desk
// the chain put 0.4 m too low, as its own 2D box shows it, under a laptop the image
// places well): nothing moves, where forcing contact (an unbounded image cost) stretches
// the desk up out of its 2D box.
TEST(Contact, ContactThatLeavesTheImageIsNotForced) {
  // The worse 2D IoU of the laptop and the desk with their detections, and the gap.
  auto run = [](double max_image_cost, double* worst_iou, double* gap) {
    Office o = office();
    YawBox& desk = o.c.state.objects[o.desk];
    desk.size.z() -= 0.4;
    desk.center.z() -= 0.2;
    Rect2 desk_seen;
    ASSERT_TRUE(projected_rect(desk, o.c.state.camera.camera, &desk_seen));
    o.c.problem.objects[o.desk].bbox2d = desk_seen;
    InferOptions options;
    options.contact_max_image_cost = max_image_cost;
    EnergyModel model(options.weights);
    model.bind(o.c.problem, o.c.state);
    rest_on_supports(options, model, &o.c.problem, &o.c.state);
    *worst_iou = 1.0;
    for (int i : {o.laptop, o.desk})
      *worst_iou = std::min(*worst_iou, projected_iou(o.c.state.objects[i], o.c.state.camera.camera,
                                                      *o.c.problem.objects[i].bbox2d));
    *gap = o.c.state.objects[o.laptop].bottom_z() - o.c.state.objects[o.desk].top_z();
  };
  double iou_capped = NAN, gap_capped = NAN, iou_forced = NAN, gap_forced = NAN;
  run(InferOptions{}.contact_max_image_cost, &iou_capped, &gap_capped);
  run(1e9, &iou_forced, &gap_forced);
  EXPECT_GT(iou_capped, 0.95);
  EXPECT_NEAR(gap_capped, 0.4, 0.01);
  EXPECT_LT(iou_forced, iou_capped - 0.2);
  EXPECT_LT(std::abs(gap_forced), 0.005);
}

// A box beside its parent, which the cheapest way onto the parent's top would carry out of
// its image by more than the cap (a laptop the image puts beside the desk, near the
// floor), rests on the floor by a slide instead: its image kept, its edge the floor's.
TEST(Contact, ABoxItsParentRefusesRestsOnTheFloorWhenASlideReachesIt) {
  Office o = office();
  YawBox& laptop = o.c.state.objects[o.laptop];
  const YawBox& desk = o.c.state.objects[o.desk];
  // Beside the desk, 5 cm above the floor, seen there.
  laptop.center.x() = desk.center.x() + desk.footprint_radius() + laptop.footprint_radius() + 0.3;
  laptop.center.z() = o.c.state.layout.bottom_z() + 0.05 + 0.5 * laptop.size.z();
  Rect2 seen;
  ASSERT_TRUE(projected_rect(laptop, o.c.state.camera.camera, &seen));
  o.c.problem.objects[o.laptop].bbox2d = seen;
  // The desk's top is in reach at a GIoU 0.03 lower (0.12 nats, by the slide the model
  // finds cheapest; 0.56 nats while the size prior was Gaussian and a larger slide cost
  // more): a cap below that refuses it, where the default 1 nat would take it.
  InferOptions options;
  options.contact_max_image_cost = 0.05;
  EnergyModel model(options.weights);
  model.bind(o.c.problem, o.c.state);
  rest_on_supports(options, model, &o.c.problem, &o.c.state);
  const SupportEdge* e = edge_of(o.c.problem, o.laptop);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->parent, ParentKind::kFloor);
  EXPECT_NEAR(o.c.state.objects[o.laptop].bottom_z(), o.c.state.layout.bottom_z(), 0.005);
  EXPECT_GT(projected_iou(o.c.state.objects[o.laptop], o.c.state.camera.camera, seen), 0.9);
  EnergyModel fresh(options.weights);
  fresh.bind(o.c.problem, o.c.state);
  EXPECT_NEAR(model.total(StateView(o.c.state)), fresh.total(StateView(o.c.state)), 1e-9);
}

// Whole inference: with the step (the default) every object of a perturbed random scene
// rests; the option turns it off and meta.contact says what it did. The default schedule:
// a shortened one leaves the chain farther from contact than users see (with 3000
// proposals a phase, one of these two scenes kept a table 0.28 m over the floor that the
// step may not close at the image's expense; over 40 such scenes with the default
// schedule one does, whether or not the tilt move is on).
TEST(Contact, InferRestsEveryObjectUnlessTurnedOff) {
  for (std::uint64_t seed : {3u, 7u}) {
    const Scene truth = make_random_scene(10, 1, seed);
    PerturbOptions perturb;
    perturb.seed = seed;
    const Scene start = perturb_scene(truth, perturb);
    InferOptions options;
    const InferResult on = infer(start, options);
    options.rest_on_supports = false;
    const InferResult off = infer(start, options);
    EXPECT_EQ(off.scene.meta["contact"]["moved"], 0);
    EXPECT_GT(on.scene.meta["contact"]["moved"].get<int>(), 0) << seed;
    const ConvertedScene c = to_problem(on.scene, CategoryTable::builtin());
    EXPECT_LT(worst_gap(c.problem, c.state), 0.005) << seed;
    const ConvertedScene d = to_problem(off.scene, CategoryTable::builtin());
    EXPECT_GT(worst_gap(d.problem, d.state), 0.005) << seed;
  }
}

}  // namespace
}  // namespace holistic
