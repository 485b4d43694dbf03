// The shared checker for energy terms: for thousands of random single-node moves, the
// incremental change a term reports (local(after) - local(before)) must equal the
// difference of two full evaluations. Moves are accepted half the time so terms with
// spatial indices see their commit() path too. Also builds random test problems.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "energy/model.h"
#include "inference/rng.h"

namespace holistic::testing {

inline HumanPose random_pose(Rng& rng, const Vec3& pelvis, bool sitting) {
  HumanPose p;
  p.pelvis_in_world = pelvis;
  p.yaw = rng.uniform(-3.14, 3.14);
  p.scale = std::exp(0.05 * rng.normal());
  const double leg = sitting ? -0.45 : -0.87;
  const double knee_x = sitting ? 0.43 : 0.02;
  for (int side = 0; side < 2; ++side) {
    const double y = side ? 0.1 : -0.1;
    p.joint_local[side ? kLeftHip : kRightHip] = Vec3(0, y, 0);
    p.joint_local[side ? kLeftKnee : kRightKnee] = Vec3(knee_x, y, sitting ? -0.02 : -0.43);
    p.joint_local[side ? kLeftAnkle : kRightAnkle] = Vec3(knee_x, y, leg);
    p.joint_local[side ? kLeftShoulder : kRightShoulder] = Vec3(0, 1.8 * y, 0.49);
    p.joint_local[side ? kLeftElbow : kRightElbow] = Vec3(0.1, 2 * y, 0.2);
    p.joint_local[side ? kLeftWrist : kRightWrist] = Vec3(0.3, 1.5 * y, 0.2);
  }
  p.joint_local[kSpine] = Vec3(0, 0, 0.24);
  p.joint_local[kThorax] = Vec3(0, 0, 0.5);
  p.joint_local[kNeck] = Vec3(0, 0, 0.6);
  p.joint_local[kHeadTop] = Vec3(0.03, 0, 0.8);
  for (int j = 1; j < kNumJoints; ++j) p.joint_local[j] += normal_vector<Vec3>(rng) * 0.02;
  return p;
}

// A crowded random scene: objects overlapping each other and the walls, people among
// them, every kind of support edge, interactions, detections and keypoints.
inline void random_problem(int num_objects, int num_humans, std::uint64_t seed, Problem* P, SceneState* S) {
  Rng rng(seed);
  *P = Problem{};
  *S = SceneState{};
  P->K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  P->image_width = 640;
  P->image_height = 480;
  S->camera.set(P->K, -0.3, 0.02);
  const double floor = -1.4;
  const double side = 1.0 + std::sqrt(num_objects + num_humans);
  S->layout.center = Vec3(0, 0.5 * side + 0.5, floor + 1.4);
  S->layout.size = Vec3(side, side + 1.0, 2.8);
  for (int i = 0; i < num_objects; ++i) {
    ObjectObservation o;
    o.category = i % 5;
    o.container = (i % 4 == 3);
    o.size_mean_m = Vec3(0.6, 0.5, 0.7);
    o.size_std_m = Vec3(0.2, 0.2, 0.2);
    if (i % 3 != 2) {
      const double x = rng.uniform(0, 500), y = rng.uniform(0, 400);
      o.bbox2d = Rect2{x, y, x + rng.uniform(10, 140), y + rng.uniform(10, 80)};
    }
    P->objects.push_back(o);
    YawBox b;
    b.size = Vec3(rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.0), rng.uniform(0.1, 1.0));
    b.center = Vec3(rng.uniform(-0.5, 0.5) * side, rng.uniform(0.3, side + 0.6), floor + rng.uniform(0, 1.2));
    b.yaw = rng.uniform(-3.14, 3.14);
    S->objects.push_back(b);
    if (i % 4 != 1) {  // most boxes measured, some not
      BoxEvidence& e = P->objects.back().box_evidence;
      e.box = b;
      e.box.center += normal_vector<Vec3>(rng) * 0.2;
      e.center_std_m = Vec3(0.3, 0.3, 0.1);
      e.size_log_std = 0.15;
    }
  }
  for (int j = 0; j < num_humans; ++j) {
    HumanObservation h;
    h.has_keypoints = (j % 3 != 2);
    for (int k = 0; k < kNumJoints; ++k) {
      h.keypoints.uv[k] = Vec2(rng.uniform(0, 640), rng.uniform(0, 480));
      h.keypoints.confidence[k] = rng.uniform() < 0.8 ? rng.uniform(0.2, 1.0) : 0.0;
    }
    h.actions[kSit] = rng.uniform();
    P->humans.push_back(h);
    const Vec3 pelvis(rng.uniform(-0.5, 0.5) * side, rng.uniform(0.5, side), floor + rng.uniform(0.5, 1.0));
    S->humans.push_back(HumanGeometry::from_pose(random_pose(rng, pelvis, j % 2 == 0)));
    if (j % 2 == 1) {
      P->humans.back().pelvis_evidence.pelvis_in_world = pelvis + normal_vector<Vec3>(rng) * 0.2;
      P->humans.back().pelvis_evidence.std_m = Vec3(0.3, 0.3, 0.2);
    }
  }
  P->camera_evidence = {-0.25, 0.0, 0.05, 1.3, 0.15};
  for (int i = 0; i < num_objects; ++i) {
    SupportEdge e{P->object_node(i), ParentKind::kFloor, -1};
    const int kind = i % 3;
    if (kind == 1) e.parent = ParentKind::kWall;
    if (kind == 2 && i > 0) {
      e.parent = ParentKind::kObject;
      e.parent_object = rng.index(i);
    }
    P->support.push_back(e);
  }
  for (int j = 0; j < num_humans; ++j) {
    SupportEdge e{P->human_node(j), ParentKind::kFloor, -1};
    if (j % 2 == 0 && num_objects > 0) {
      e.parent = ParentKind::kObject;
      e.parent_object = rng.index(num_objects);
      P->hoi.push_back({j, kSit, e.parent_object});
      P->hoi.push_back({j, kRead, rng.index(num_objects)});
    }
    P->support.push_back(e);
  }
  P->reset_movable();
}

// A random new value for `node` (large steps: the check is about bookkeeping, not
// about sampling).
inline void random_value(const Problem& P, const SceneState& S, NodeId node, Rng& rng, NodeValue* v) {
  if (node == kCameraNode) {
    v->camera = S.camera;
    v->camera.set(P.K, S.camera.pitch_rad + 0.05 * rng.normal(), S.camera.roll_rad + 0.05 * rng.normal());
  } else if (node == kLayoutNode) {
    v->box = S.layout;
    v->box.size += normal_vector<Vec3>(rng) * 0.3;
    v->box.size = v->box.size.cwiseMax(0.5);
    v->box.center += normal_vector<Vec3>(rng) * 0.2;
  } else if (P.is_object_node(node)) {
    v->box = S.objects[P.object_index(node)];
    v->box.center += normal_vector<Vec3>(rng) * 0.3;
    v->box.yaw += 0.5 * rng.normal();
    v->box.size *= std::exp(0.2 * rng.normal());
  } else {
    v->human = S.humans[P.human_index(node)];
    v->human.pose.pelvis_in_world += normal_vector<Vec3>(rng) * 0.3;
    v->human.pose.yaw += 0.5 * rng.normal();
    v->human.pose.scale *= std::exp(0.05 * rng.normal());
    v->human.update();
  }
}

inline void store_value(const Problem& P, NodeId node, const NodeValue& v, SceneState* S) {
  if (node == kCameraNode) S->camera = v.camera;
  else if (node == kLayoutNode) S->layout = v.box;
  else if (P.is_object_node(node)) S->objects[P.object_index(node)] = v.box;
  else S->humans[P.human_index(node)] = v.human;
}

// The check itself, over every term of the model (and the weighted model total).
inline void expect_incremental_equals_full(EnergyModel& model, const Problem& P, SceneState S,
                                           int moves, std::uint64_t seed) {
  model.bind(P, S);
  Rng rng(seed);
  NodeValue v;
  int checked = 0;
  for (int m = 0; m < moves; ++m) {
    const NodeId node = rng.index(P.num_nodes());
    random_value(P, S, node, rng, &v);
    SceneState moved = S;
    store_value(P, node, v, &moved);
    const StateView before(S), after(S, P, node, v), after_full(moved);
    for (int t = 0; t < kNumTerms; ++t) {
      const EnergyTerm& term = model.term(t);
      const double incremental = term.change(before, after, node);
      const double full = term.value(after_full) - term.value(before);
      const double tol = 1e-9 * std::max(1.0, std::abs(term.value(before)));
      ASSERT_NEAR(incremental, full, tol)
          << "term " << term.name() << ", move " << m << " of node " << node;
      if (!term.reads(node)) {
        ASSERT_EQ(incremental, 0.0) << term.name() << " reads node " << node;
      }
      ++checked;
    }
    // Both directions at once: each value bit for bit its own local().
    NodeValue w;
    random_value(P, S, node, rng, &w);
    const StateView other(S, P, node, w);
    for (int t = 0; t < kNumTerms; ++t) {
      double a = 0, b = 0;
      model.term(t).local_pair(after, other, node, &a, &b);
      ASSERT_EQ(a, model.term(t).local(after, node)) << model.term(t).name() << ", move " << m;
      ASSERT_EQ(b, model.term(t).local(other, node)) << model.term(t).name() << ", move " << m;
    }
    double pair_a = 0, pair_b = 0;
    model.local_pair(after, other, node, &pair_a, &pair_b);
    ASSERT_EQ(pair_a, model.local(after, node)) << "model, move " << m;
    ASSERT_EQ(pair_b, model.local(other, node)) << "model, move " << m;
    model.local_pair(before, other, node, &pair_a, &pair_b);  // one of them the bound state
    ASSERT_EQ(pair_a, model.local(before, node)) << "model, move " << m;
    ASSERT_EQ(pair_b, model.local(other, node)) << "model, move " << m;
    const double model_change = model.local(after, node) - model.local(before, node);
    ASSERT_NEAR(model_change, model.total(after_full) - model.total(before),
                1e-9 * std::max(1.0, std::abs(model.total(before))));
    if (rng.uniform() < 0.5) {
      S = moved;
      model.commit(S, node);
    }
  }
  EXPECT_EQ(checked, moves * kNumTerms);
}

}  // namespace holistic::testing
