// Synth layer: generated scenes are valid documents with physically consistent truth
// (support, no collisions, people in view, interactions at their objects), the
// observations carry no 3D, the noise model behaves as configured, and everything is
// deterministic per seed. The shifted world (SynthWorld::kShifted) passes the same
// checks of consistency; synth_world_test.cc checks how it differs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "energy/hoi_prior.h"
#include "energy/human_volume.h"
#include "eval/metrics.h"
#include "inference/infer.h"
#include "scene/categories.h"
#include "scene/io.h"
#include "synth/builder.h"
#include "synth/generator.h"

namespace holistic {
namespace {

std::vector<SynthScene> scenes(int n, const SynthOptions& o = {}) {
  std::vector<SynthScene> out;
  for (int i = 0; i < n; ++i) out.push_back(generate_scene(o, i));
  return out;
}

const std::vector<SynthScene>& default_scenes() {
  static const std::vector<SynthScene> s = scenes(30);
  return s;
}

SynthOptions shifted_options() {
  SynthOptions o;
  o.world = SynthWorld::kShifted;
  return o;
}

// 40, not 30: laptops are rarer in the shifted world (12 of its first 200 scenes), and
// the checks want every interaction seen (with its own sitting offsets, 2026-12-25, its
// first 30 scenes have none).
const std::vector<SynthScene>& shifted_scenes() {
  static const std::vector<SynthScene> s = scenes(40, shifted_options());
  return s;
}

TEST(Synth, SameSeedSameScenesAndSeedRangesCompose) {
  SynthOptions a;
  a.seed = 5;
  const std::string first = scene_to_json(generate_scene(a, 3).initial).dump();
  EXPECT_EQ(first, scene_to_json(generate_scene(a, 3).initial).dump());
  SynthOptions b;
  b.seed = 8;  // scene 0 of seed 8 is scene 3 of seed 5
  const SynthScene s = generate_scene(b, 0);
  EXPECT_EQ(first, scene_to_json(s.initial).dump());
  EXPECT_EQ(s.name, "scene_000008");
  EXPECT_NE(first, scene_to_json(generate_scene(a, 4).initial).dump());
}

// Camera heights (m) and angles (degrees) within the given ranges; SUN RGB-D intrinsics;
// the camera inside its room.
void expect_cameras_in(const std::vector<SynthScene>& all, double min_height, double max_height, double min_pitch,
                       double max_pitch, double max_roll) {
  constexpr double kDeg = M_PI / 180;
  for (const SynthScene& s : all) {
    double pitch, roll;
    pitch_roll_from_cam_from_world(s.truth.camera.cam_from_world, &pitch, &roll);
    EXPECT_GE(pitch, min_pitch * kDeg - 1e-9);
    EXPECT_LE(pitch, max_pitch * kDeg + 1e-9);
    EXPECT_LE(std::abs(roll), max_roll * kDeg + 1e-9);
    const double height = -s.truth.layout->bottom_z();
    EXPECT_GE(height, min_height);
    EXPECT_LE(height, max_height);
    const int w = s.truth.image->width;
    EXPECT_TRUE(w == 730 || w == 640) << w;
    EXPECT_GT(s.truth.camera.K(0, 0), 500);
    // The camera is inside its room.
    EXPECT_TRUE(s.truth.layout->contains(Vec3::Zero()));
  }
}

TEST(Synth, CamerasAndRoomsFollowTheSunRgbdRanges) { expect_cameras_in(default_scenes(), 1.0, 1.8, -30, 5, 5); }
TEST(Synth, ShiftedCamerasStandLowAndHighAndTiltFurther) {
  expect_cameras_in(shifted_scenes(), 0.8, 2.3, -45, 12, 8);
}

void expect_physically_consistent(const std::vector<SynthScene>& all) {
  const CategoryTable& cats = CategoryTable::builtin();
  int on_objects = 0, on_walls = 0, humans = 0;
  for (const SynthScene& sc : all) {
    const Scene& s = sc.truth;
    ASSERT_GE(s.objects.size(), 2u) << sc.name;
    ASSERT_GE(s.humans.size(), 1u) << sc.name;
    std::set<std::string> held;
    for (const HoiRelation& r : s.hoi)
      if (r.action == "read" || r.action == "call" || r.action == "hold") held.insert(r.object);
    std::set<std::string> supported;
    for (const SupportRelation& r : s.support) {
      supported.insert(r.child);
      const int c = s.find_object(r.child);
      if (c < 0) continue;
      const YawBox& b = *s.objects[c].box3d;
      EXPECT_EQ(held.count(r.child), 0u) << "a held object has no supporter";
      if (r.parent == "floor") {
        EXPECT_NEAR(b.bottom_z(), s.layout->bottom_z(), 1e-9) << sc.name << " " << r.child;
      } else if (r.parent == "wall") {
        ++on_walls;
        EXPECT_LT(volume_outside(b, *s.layout), 1e-9);
      } else {
        ++on_objects;
        const YawBox& p = *s.objects[s.find_object(r.parent)].box3d;
        EXPECT_NEAR(b.bottom_z(), p.top_z(), 1e-9);
        EXPECT_GT(xy_overlap_ratio(b, p), 0.99) << sc.name << " " << r.child << " on " << r.parent;
        EXPECT_GE(cats.support_probability(s.objects[c].category, s.objects[s.find_object(r.parent)].label), 0.03);
      }
    }
    for (const SceneObject& o : s.objects) EXPECT_TRUE(supported.count(o.id) || held.count(o.id)) << o.id;
    // No two pieces of furniture overlap (containers may hold, children touch parents).
    for (size_t a = 0; a < s.objects.size(); ++a)
      for (size_t b = a + 1; b < s.objects.size(); ++b) {
        if (held.count(s.objects[a].id) || held.count(s.objects[b].id)) continue;
        EXPECT_LT(intersection_volume(*s.objects[a].box3d, *s.objects[b].box3d), 1e-6)
            << sc.name << " " << s.objects[a].id << " " << s.objects[b].id;
      }
    for (const SceneHuman& h : s.humans) {
      ++humans;
      EXPECT_TRUE(supported.count(h.id));
      // People stand on the floor or sit on their seat; their joints are mostly in view.
      const HumanGeometry g = HumanGeometry::from_pose(*h.pose);
      if (h.actions.count("sit")) {
        EXPECT_GT(g.sole_z(), s.layout->bottom_z() - 0.12);
      }
      else EXPECT_NEAR(g.sole_z(), s.layout->bottom_z(), 1e-6);
      int seen = 0;
      for (const Vec3& p : h.keypoints_raw) seen += p.z() > 0;
      EXPECT_GE(seen, 14);
    }
  }
  EXPECT_GT(on_objects, 10);
  EXPECT_GT(on_walls, 0);
  EXPECT_GE(humans, 40);
}

TEST(Synth, TruthIsPhysicallyConsistent) { expect_physically_consistent(default_scenes()); }
TEST(Synth, ShiftedTruthIsPhysicallyConsistent) { expect_physically_consistent(shifted_scenes()); }

void expect_actions_next_to_their_objects(const std::vector<SynthScene>& all) {
  const HoiPriors& priors = HoiPriors::builtin();
  std::map<std::string, int> seen;
  for (const SynthScene& sc : all) {
    const Scene& s = sc.truth;
    for (const HoiRelation& r : s.hoi) {
      ++seen[r.action];
      const SceneHuman& h = s.humans[s.find_human(r.human)];
      EXPECT_EQ(h.actions.count(r.action), 1u);
      const Action a = *parse_action(r.action);
      const SceneObject& o = s.objects[s.find_object(r.object)];
      EXPECT_TRUE(CategoryTable::builtin().takes_part_in(o.category, r.action));
      // The object's anchor (its centre; a seat's surface as the model reads it, half a
      // chair's or sofa's box up and a stool's top, at the place sat on) is near the
      // prior's best place:
      // within 0.3 m for hand objects, 0.35 m for seats (the shifted world's seats are
      // not where the model's fraction of the box puts them), 0.45 m for tables (a chair
      // is pushed back until it clears the table).
      const HoiPrior& prior = priors[a];
      const Joints3 j = h.pose->joints_in_world();
      const Vec3 anchor =
          prior.anchor_for(*o.box3d, o.label == "chair" || o.label == "sofa" ? 0.45 / 0.85 : 1.0, j, h.pose->yaw);
      double d = INFINITY;
      if (prior.nearest) {
        for (int k : prior.key_joints) {
          Joints3 only = j;
          for (int other : prior.key_joints) only[other] = j[k];
          d = std::min(d, (anchor - prior.best_anchor(only, h.pose->yaw)).norm());
        }
      } else {
        d = (anchor - prior.best_anchor(j, h.pose->yaw)).norm();
      }
      EXPECT_LT(d, a == kSitAt ? 0.45 : a == kSit ? 0.35 : 0.3) << sc.name << " " << r.human << " " << r.action;
    }
    for (const SceneHuman& h : s.humans) {
      // Every interaction label of a person has its object; sit_at comes with sit.
      for (const auto& [label, p] : h.actions) {
        const auto a = parse_action(label);
        ASSERT_TRUE(a.has_value());
        if (!is_interaction(*a)) continue;
        bool found = false;
        for (const HoiRelation& r : s.hoi) found = found || (r.human == h.id && r.action == label);
        EXPECT_TRUE(found) << h.id << " " << label;
      }
      if (h.actions.count("sit_at")) {
        EXPECT_TRUE(h.actions.count("sit"));
      }
      if (h.actions.count("use_laptop")) {
        EXPECT_TRUE(h.actions.count("sit_at"));
      }
    }
  }
  for (const char* a : {"sit", "sit_at", "use_laptop", "read", "call", "hold"}) EXPECT_GT(seen[a], 0) << a;
}

TEST(Synth, PeopleDoRealisticActionsNextToTheirObjects) { expect_actions_next_to_their_objects(default_scenes()); }
TEST(Synth, ShiftedPeopleDoRealisticActionsNextToTheirObjects) {
  expect_actions_next_to_their_objects(shifted_scenes());
}

void expect_2d_observations_and_a_perturbed_start(const std::vector<SynthScene>& all) {
  for (const SynthScene& sc : all) {
    const Scene& obs = sc.observations;
    EXPECT_FALSE(obs.has_rotation);
    EXPECT_FALSE(obs.layout.has_value());
    EXPECT_TRUE(obs.support.empty() && obs.hoi.empty());
    for (const SceneObject& o : obs.objects) {
      EXPECT_FALSE(o.box3d.has_value());
      ASSERT_TRUE(o.bbox2d.has_value());
      EXPECT_GE(o.bbox2d->x1, 0);
      EXPECT_LE(o.bbox2d->x2, obs.image->width);
    }
    for (const SceneHuman& h : obs.humans) EXPECT_FALSE(h.pose.has_value());
    const nlohmann::json doc = scene_to_json(obs);
    EXPECT_FALSE(doc["camera"].contains("cam_from_world"));
    EXPECT_FALSE(doc.contains("layout"));
    // init.json: the same observations with a 3D state, no relations.
    const Scene& init = sc.initial;
    ASSERT_EQ(init.objects.size(), obs.objects.size());
    EXPECT_TRUE(init.has_rotation);
    EXPECT_TRUE(init.support.empty() && init.hoi.empty());
    for (size_t i = 0; i < init.objects.size(); ++i) {
      EXPECT_EQ(init.objects[i].bbox2d->x1, obs.objects[i].bbox2d->x1);
      ASSERT_TRUE(init.objects[i].box3d.has_value());
      const int t = sc.truth.find_object(init.objects[i].id);
      if (t >= 0) {
        EXPECT_GT((init.objects[i].box3d->center - sc.truth.objects[t].box3d->center).norm(), 1e-6);
      }
    }
  }
}

TEST(Synth, ObservationsHoldOnly2dAndTheInitialStateIsPerturbed) {
  expect_2d_observations_and_a_perturbed_start(default_scenes());
}
TEST(Synth, ShiftedObservationsHoldOnly2dAndTheInitialStateIsPerturbed) {
  expect_2d_observations_and_a_perturbed_start(shifted_scenes());
}

TEST(Synth, DetectorMissesSmallObjectsMoreAndNoiseSettingsTakeEffect) {
  const CategoryTable& cats = CategoryTable::builtin();
  SynthOptions o;
  o.detection.false_positives = 1.0;
  // By pixel size (what the model keys on) and by category (small objects are small).
  int tiny = 0, tiny_missed = 0, big = 0, big_missed = 0, small = 0, small_missed = 0, other = 0, other_missed = 0;
  int fps = 0;
  // 120 scenes: about 130 tiny boxes, so the miss rate's binomial spread (0.044) stays
  // well inside the tolerance.
  for (const SynthScene& sc : scenes(120, o)) {
    for (const SceneObject& t : sc.truth.objects) {
      if (!t.bbox2d) continue;
      const bool missed = sc.observations.find_object(t.id) < 0;
      const double px = std::sqrt(t.bbox2d->area());
      if (px <= 24) tiny++, tiny_missed += missed;
      if (px >= 120) big++, big_missed += missed;
      (cats[t.category].small ? small : other)++;
      (cats[t.category].small ? small_missed : other_missed) += missed;
    }
    for (const SceneObject& d : sc.observations.objects) fps += sc.truth.find_object(d.id) < 0;
  }
  ASSERT_GT(tiny, 20);
  ASSERT_GT(big, 100);
  EXPECT_NEAR(double(tiny_missed) / tiny, 0.45, 0.15);  // configured: 0.45 at <= 24 px
  EXPECT_NEAR(double(big_missed) / big, 0.03, 0.03);    // 0.03 at >= 120 px
  EXPECT_GT(double(small_missed) / small, 2.0 * other_missed / other);
  EXPECT_GT(fps, 60);  // one per scene expected (Poisson)
  EXPECT_LT(fps, 190);

  // A perfect detector and a noise-free initial state reproduce the truth.
  SynthOptions clean;
  clean.detection = {0, 0, 0, 24, 120, 0, 0, 0, 0};
  clean.init = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (const SynthScene& sc : scenes(5, clean)) {
    const EvalSums e = evaluate_scene(sc.initial, sc.truth);
    EXPECT_NEAR(e.iou3d.value(), 1.0, 1e-9);
    EXPECT_NEAR(e.iou2d.value(), 1.0, 1e-9);
    EXPECT_NEAR(e.pose3d_m.value(), 0.0, 1e-9);
    EXPECT_NEAR(e.pitch_err_deg.value(), 0.0, 1e-9);
    EXPECT_EQ(e.miss.sum, 0.0);
    ASSERT_EQ(sc.observations.humans.size(), sc.truth.humans.size());
    for (size_t j = 0; j < sc.truth.humans.size(); ++j)
      for (const auto& [label, p] : sc.truth.humans[j].actions) EXPECT_GE(sc.observations.humans[j].actions.at(label), 0.7);
  }
}

TEST(Synth, ModalBoxesBoundTheVisiblePartAndHiddenObjectsAreMissed) {
  SynthOptions amodal;
  amodal.detection = {0, 0, 0, 24, 120, 0, 0, 0, 0};  // no jitter, no misses, no false boxes
  SynthOptions modal = amodal;
  modal.detection.modal = true;
  int detected = 0, cut = 0, hidden = 0, cut_from_below = 0;
  for (int k = 0; k < 60; ++k) {
    const SynthScene a = generate_scene(amodal, k), m = generate_scene(modal, k);
    ASSERT_EQ(scene_to_json(a.truth).dump(), scene_to_json(m.truth).dump());  // the same scene
    for (const SceneObject& t : m.truth.objects) {
      // Amodal and without misses, every object in view is seen but the ones under 2 px.
      if (!t.bbox2d || a.observations.find_object(t.id) < 0) continue;
      const int i = m.observations.find_object(t.id);
      if (i < 0) {
        ++hidden;
        continue;
      }
      ++detected;
      const Rect2& box = *m.observations.objects[i].bbox2d;
      const Rect2& full = *t.bbox2d;
      // Inside the whole projection (rounded to 1e-3 px), and within a grid cell of it
      // when nothing hides a side.
      EXPECT_GE(box.x1, full.x1 - 1e-3);
      EXPECT_GE(box.y1, full.y1 - 1e-3);
      EXPECT_LE(box.x2, full.x2 + 1e-3);
      EXPECT_LE(box.y2, full.y2 + 1e-3);
      if (box.area() < 0.9 * full.area()) ++cut;
      if (box.y2 < full.y2 - 0.1 * full.height()) ++cut_from_below;
    }
  }
  std::printf("[modal detections, 60 scenes] %d seen (%d cut by more than 10 %% of their area, %d from below), "
              "%d hidden and missed\n", detected, cut, cut_from_below, hidden);
  ASSERT_GT(detected, 200);
  EXPECT_GT(cut, detected / 20);         // furniture behind furniture, things behind people
  EXPECT_GT(cut_from_below, 5);          // a table's legs behind the chairs in front of it
  EXPECT_GT(hidden, 0);                  // a phone inside a fist, a cup behind a laptop
  EXPECT_LT(hidden, detected / 4);  // 60 of 291 (people at i3DB's stature, 2026-12-24)
}

TEST(Synth, WrittenScenesReadBackAsTheyWereGenerated) {
  const std::string dir = testing::TempDir() + "/synth_test_out";
  std::filesystem::remove_all(dir);
  const SynthScene s = generate_scene(SynthOptions{}, 1);  // one whose second round trip drifts
  write_synth_scene(dir, s);
  for (const auto& [file, scene] : {std::pair{"obs.json", &s.observations}, {"init.json", &s.initial},
                                    {"gt.json", &s.truth}}) {
    const Scene back = read_scene_file(dir + "/" + s.name + "/" + file);
    EXPECT_EQ(scene_to_json(back).dump(), scene_to_json(*scene).dump()) << file;
    for (size_t j = 0; j < back.humans.size(); ++j) {
      if (!back.humans[j].pose) continue;
      for (int k = 0; k < kNumJoints; ++k) {  // exactly, not to the last digit printed
        ASSERT_EQ(back.humans[j].pose->joint_local[k], scene->humans[j].pose->joint_local[k]) << file;
      }
    }
  }
  // Inference from the file equals inference from memory.
  InferOptions io;
  io.phase1.iterations = io.phase3.iterations = 1500;
  io.phase4.iterations = 300;
  const Scene back = read_scene_file(dir + "/" + s.name + "/init.json");
  EXPECT_EQ(scene_to_json(infer(back, io).scene).dump(), scene_to_json(infer(s.initial, io).scene).dump());
  std::filesystem::remove_all(dir);
}

TEST(Synth, OptionsValidate) {
  SynthOptions o;
  std::string why;
  EXPECT_TRUE(o.validate(&why)) << why;
  o.max_humans = 0;
  o.min_humans = 1;
  EXPECT_FALSE(o.validate(&why));
  o = SynthOptions{};
  o.detection.miss_small = 1.5;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_NE(why.find("miss_small"), std::string::npos);
  o = SynthOptions{};
  o.init.wall_m = NAN;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_THROW(generate_scene(o, 0), std::invalid_argument);
  o = SynthOptions{};
  o.world = static_cast<SynthWorld>(7);
  EXPECT_FALSE(o.validate(&why));
  EXPECT_NE(why.find("world"), std::string::npos);
  SynthWorld w = SynthWorld::kModelPriors;
  EXPECT_TRUE(parse_synth_world("shifted", &w));
  EXPECT_EQ(w, SynthWorld::kShifted);
  EXPECT_TRUE(parse_synth_world("model-priors", &w));
  EXPECT_EQ(w, SynthWorld::kModelPriors);
  EXPECT_FALSE(parse_synth_world("Shifted", &w));
  EXPECT_EQ(std::string(synth_world_name(SynthWorld::kShifted)), "shifted");
}

}  // namespace
}  // namespace holistic
