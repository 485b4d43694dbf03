// The scene half of `holistic init`: camera estimation, object boxes and supports, the
// room, the pipeline and `run`, and the adapters; with the issue's figures printed
// (synthetic Table 1 metrics after init and after run, SUN RGB-D camera and 3D IoU,
// Total3D demo plausibility). Real-data tests skip without ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "energy/support.h"
#include "init/adapters.h"
#include "init/scene_init.h"
#include "scene/io.h"
#include "shared_data.h"
#include "eval/metrics.h"
#include "synth/builder.h"
#include "synth/generator.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

Scene observations_of(const Scene& truth) { return observations_only(truth); }

double true_height(const Scene& t) { return -t.layout->bottom_z(); }
void true_angles(const Scene& t, double* p, double* r) { pitch_roll_from_cam_from_world(t.camera.cam_from_world, p, r); }

// Table 1's object metrics against a truth: 2D IoU of the projected box (clipped to the
// image, as the truth's boxes are) with the truth's 2D box, 3D IoU, and the error of the
// camera-to-centre distance (m). Means over the truth's objects that have a 2D box.
struct Table1 {
  double iou2d = 0, iou3d = 0, depth = 0;
  int n = 0;
  void add(const Table1& o) {
    iou2d += o.iou2d;
    iou3d += o.iou3d;
    depth += o.depth;
    n += 1;
  }
  Table1 mean() const { return {iou2d / n, iou3d / n, depth / n, n}; }
};
Table1 table1(const Scene& est, const Scene& truth) {
  Table1 m;
  for (const SceneObject& t : truth.objects) {
    const int k = est.find_object(t.id);
    if (!t.bbox2d || !t.box3d || k < 0 || !est.objects[k].box3d) continue;
    const YawBox& b = *est.objects[k].box3d;
    Rect2 r;
    const bool seen = projected_rect(b, est.camera, est.image->width, est.image->height, &r);
    m.iou2d += seen ? rect_iou(r, *t.bbox2d) : 0.0;
    m.iou3d += iou3d(b, *t.box3d);
    m.depth += std::abs(b.center.norm() - t.box3d->center.norm());
    ++m.n;
  }
  if (m.n) m = {m.iou2d / m.n, m.iou3d / m.n, m.depth / m.n, m.n};
  return m;
}

SceneInitOptions variant() {
  SceneInitOptions o;
  if (const char* v = std::getenv("INIT_SKIP_HIDDEN")) o.camera.skip_hidden_bottoms = std::atoi(v);
  if (const char* v = std::getenv("INIT_HIDDEN_BOTTOMS")) o.objects.hidden_bottoms = std::atoi(v);
  if (const char* v = std::getenv("INIT_HIDDEN_PENALTY")) o.objects.hidden_bottom_penalty = std::atof(v);
  if (const char* v = std::getenv("INIT_RUN_WALL_STD")) o.run_layout_wall_std_m = std::atof(v);
  if (const char* v = std::getenv("INIT_ROLL_STD")) o.camera.roll_prior_std_rad = std::atof(v) * M_PI / 180;
  if (const char* v = std::getenv("INIT_PITCH_STD")) o.camera.pitch_prior_std_rad = std::atof(v) * M_PI / 180;
  return o;
}

// Synthetic scenes: the office (seed 0) and random rooms of 10 objects, 2 people.
Scene synthetic(int k) { return k == 0 ? make_office_scene() : make_random_scene(10, 2, k); }

TEST(CameraInit, RecoversPitchRollHeightFromFloorEvidence) {
  double worst_pitch = 0, worst_roll = 0, worst_h = 0;
  for (int k = 0; k < 6; ++k) {
    const Scene t = synthetic(k);
    const CameraEstimate e = estimate_camera(observations_of(t), CameraInitOptions{});
    double p, r;
    true_angles(t, &p, &r);
    EXPECT_EQ(e.source, "estimated");
    EXPECT_GT(e.evidence_objects, 0);
    worst_pitch = std::max(worst_pitch, std::abs(e.pitch_rad - p) / kDeg);
    worst_roll = std::max(worst_roll, std::abs(e.roll_rad - r) / kDeg);
    worst_h = std::max(worst_h, std::abs(e.height_m - true_height(t)));
  }
  std::printf("[camera, first pass, 6 synthetic scenes] worst |error|: pitch %.2f deg, roll %.2f deg, height %.3f m\n",
              worst_pitch, worst_roll, worst_h);
  EXPECT_LT(worst_pitch, 3.0);
  EXPECT_LT(worst_roll, 1.5);
  EXPECT_LT(worst_h, 0.25);
}

TEST(CameraInit, ImpliedHeightsAreRightAtTheTrueCamera) {
  const Scene t = make_random_scene(10, 2, 3);
  for (const HeightEvidence& e : collect_height_evidence(t, CameraInitOptions{})) {
    if (e.top_cut) continue;
    const double z = implied_height(e, t.camera.K, t.camera.cam_from_world, true_height(t));
    EXPECT_NEAR(z / e.top_height_m, 1.0, 0.06) << (e.human ? "human " : "object ") << e.index;
  }
}

TEST(CameraInit, PriorWithoutEvidenceAndGivenRotationKept) {
  Scene empty = observations_of(make_office_scene());
  empty.objects.clear();
  empty.humans.clear();
  const CameraInitOptions o;
  const CameraEstimate e = estimate_camera(empty, o);
  EXPECT_EQ(e.source, "prior");
  EXPECT_DOUBLE_EQ(e.pitch_rad, o.pitch_prior_mean_rad);
  EXPECT_DOUBLE_EQ(e.roll_rad, 0.0);
  EXPECT_DOUBLE_EQ(e.height_m, o.height_prior_mean_m);

  const Scene t = make_office_scene();
  Scene with_rotation = observations_of(t);
  with_rotation.camera.cam_from_world = t.camera.cam_from_world;
  with_rotation.has_rotation = true;
  const CameraEstimate g = estimate_camera(with_rotation, o);
  EXPECT_EQ(g.source, "given_rotation");
  double p, r;
  true_angles(t, &p, &r);
  EXPECT_NEAR(g.pitch_rad, p, 1e-12);
  EXPECT_NEAR(g.height_m, true_height(t), 0.15);

  // A known height holds through both passes; only the angles are estimated.
  SceneInitOptions known = variant();
  known.camera.known_height_m = 1.55;
  const InitResult k = init_scene(observations_of(t), known);
  EXPECT_DOUBLE_EQ(k.report.camera.height_m, 1.55);
  EXPECT_NEAR(k.scene.layout->bottom_z(), -1.55, 1e-12);

  std::string why;
  CameraInitOptions bad;
  bad.pitch_min_rad = 1.0;
  EXPECT_FALSE(bad.validate(&why));
  EXPECT_NE(why.find("pitch"), std::string::npos);
}

// Objects of one category share their weight (same_category_correlation): at rho = 1 a
// detection repeated four times says what it says once, at rho = 0 four times as much.
TEST(CameraInit, ObjectsOfOneCategoryWeighAsOneModel) {
  const Scene office = observations_of(make_office_scene());
  const int chair = office.find_object("chair2");
  ASSERT_GE(chair, 0);
  Scene once = office;
  once.humans.clear();
  once.objects = {office.objects[chair]};
  Scene four = once;
  for (int k = 1; k < 4; ++k) {
    four.objects.push_back(office.objects[chair]);
    four.objects.back().id += "_" + std::to_string(k);
  }
  CameraInitOptions o;
  o.refine_with_objects = false;
  ASSERT_DOUBLE_EQ(o.same_category_correlation, 1.0);  // the default
  const std::vector<HeightEvidence> e1 = collect_height_evidence(once, o), e4 = collect_height_evidence(four, o);
  ASSERT_EQ(e1.size(), 1u);
  ASSERT_EQ(e4.size(), 4u);
  for (const HeightEvidence& e : e4) EXPECT_DOUBLE_EQ(e.weight, e1[0].weight / 4.0);
  const CameraEstimate c1 = estimate_camera(once, o), c4 = estimate_camera(four, o);
  EXPECT_NEAR(c4.height_m, c1.height_m, 1e-9);
  EXPECT_NEAR(c4.pitch_rad, c1.pitch_rad, 1e-9);
  // Independent: each keeps its own weight, and four outweigh the priors more.
  o.same_category_correlation = 0.0;
  for (const HeightEvidence& e : collect_height_evidence(four, o)) EXPECT_DOUBLE_EQ(e.weight, e1[0].weight);
  o.same_category_correlation = 0.5;  // 1 / (1 + 3 * 0.5)
  for (const HeightEvidence& e : collect_height_evidence(four, o)) EXPECT_DOUBLE_EQ(e.weight, e1[0].weight / 2.5);
  // Other categories keep theirs.
  Scene mixed = four;
  const int desk = office.find_object("desk1");
  ASSERT_GE(desk, 0);
  mixed.objects.push_back(office.objects[desk]);
  const std::vector<HeightEvidence> em = collect_height_evidence(mixed, CameraInitOptions{});
  Scene desk_alone = once;
  desk_alone.objects = {office.objects[desk]};
  const std::vector<HeightEvidence> ed = collect_height_evidence(desk_alone, CameraInitOptions{});
  ASSERT_EQ(ed.size(), 1u);
  ASSERT_EQ(em.size(), 5u);
  EXPECT_DOUBLE_EQ(em.back().weight, ed[0].weight);
  EXPECT_DOUBLE_EQ(em.front().weight, e1[0].weight / 4.0);
  std::string why;
  o.same_category_correlation = 1.5;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_NE(why.find("same_category_correlation"), std::string::npos);
}

TEST(ObjectInit, FitsADetectionAtTheTrueCamera) {
  const Scene t = make_office_scene();
  const SceneObject& chair = t.objects[t.find_object("chair2")];
  const Category& c = CategoryTable::builtin()[chair.category];
  FitRequest q;
  q.camera = &t.camera;
  q.image_width = t.image->width;
  q.image_height = t.image->height;
  q.detection = *chair.bbox2d;
  q.size_mean_m = c.size_mean_m;
  q.size_std_m = c.size_std_m;
  q.support_z = t.layout->bottom_z();
  q.yaw = chair.box3d->yaw;
  const BoxFit f = fit_box(q, ObjectInitOptions{});
  ASSERT_TRUE(f.ok);
  EXPECT_GT(f.iou, 0.99);
  EXPECT_NEAR(f.box.bottom_z(), t.layout->bottom_z(), 1e-9);  // rests on the floor
  EXPECT_GT(iou3d(f.box, *chair.box3d), 0.8);
}

TEST(ObjectInit, PlacesSmallObjectsOnTheirSupporter) {
  const Scene t = make_office_scene();
  Scene s = observations_of(t);
  s.camera.cam_from_world = t.camera.cam_from_world;
  s.has_rotation = true;
  const ObjectInitReport rep = init_objects(&s, t.layout->bottom_z(), ObjectInitOptions{});
  for (const ObjectInitEntry& e : rep.objects) {
    EXPECT_EQ(e.parent, e.id == "laptop1" ? "desk1" : "floor") << e.id;
    EXPECT_GT(e.iou, 0.95) << e.id;
  }
  const YawBox& laptop = *s.objects[s.find_object("laptop1")].box3d;
  const YawBox& desk = *s.objects[s.find_object("desk1")].box3d;
  EXPECT_NEAR(laptop.bottom_z(), desk.top_z(), 1e-9);
}

TEST(LayoutInit, ContainsEverythingAndTheCamera) {
  InitResult r = init_scene(observations_of(make_random_scene(10, 2, 4)), variant());
  const YawBox& room = *r.scene.layout;
  EXPECT_NEAR(room.bottom_z(), -r.report.camera.height_m, 1e-9);
  EXPECT_TRUE(room.contains(Vec3::Zero()));
  for (const SceneObject& o : r.scene.objects) EXPECT_LT(volume_outside(*o.box3d, room), 1e-9) << o.id;
  for (const SceneHuman& h : r.scene.humans) {
    if (!h.pose) continue;
    for (const Vec3& j : h.pose->joints_in_world()) EXPECT_TRUE(room.contains(j)) << h.id;
  }
  EXPECT_GE(room.size.z(), LayoutInitOptions{}.height_m - 1e-9);
}

// The issue's first figure: observations only, Table 1 after init and after run.
TEST(SceneInit, SyntheticTable1AfterInitAndRun) {
  constexpr int kScenes = 10;
  Table1 init_sum, run_sum, cold_sum;
  double ms = 0;
  InferOptions cold;  // every phase started cold, for the record
  for (PhaseSchedule* p : {&cold.phase1, &cold.phase3, &cold.phase4}) {
    p->t_start = 0.003;
    p->t_end = 0.001;
  }
  // The chain's figures over three inference seeds: on ten scenes one seed's 3D IoU
  // swings by about 0.01 (seeds 1-5 at 2026-12-25: 0.368-0.394), more than the margin.
  constexpr int kSeeds = 3;
  for (int k = 0; k < kScenes; ++k) {
    const Scene t = synthetic(k);
    const Scene obs = observations_of(t);
    for (int seed = 1; seed <= kSeeds; ++seed) {
      InferOptions io;
      io.seed = seed;
      const RunResult run = init_and_infer(obs, variant(), io);
      run_sum.add(table1(run.scene, t));
      if (seed == 1) {
        init_sum.add(table1(run.initial, t));
        ms += run.init.milliseconds;
      }
    }
    cold_sum.add(table1(init_and_infer(obs, variant(), cold).scene, t));
  }
  const Table1 a = init_sum.mean(), b = run_sum.mean(), c = cold_sum.mean();
  std::printf("[Table 1, %d synthetic scenes, observations only]  2D IoU   3D IoU   depth (m)\n", kScenes);
  std::printf("  after init                                  %6.3f   %6.3f   %6.3f   (init %.1f ms/scene)\n",
              a.iou2d, a.iou3d, a.depth, ms / kScenes);
  std::printf("  after run (infer's default schedule)        %6.3f   %6.3f   %6.3f\n", b.iou2d, b.iou3d, b.depth);
  std::printf("  after run (all phases cold, t 0.003)        %6.3f   %6.3f   %6.3f\n", c.iou2d, c.iou3d, c.depth);
  EXPECT_GT(a.iou2d, 0.95);
  EXPECT_GT(a.iou3d, 0.35);
  EXPECT_LT(a.depth, 0.2);
  // On these exact, noise-free boxes of category-mean sizes init is all but right; run
  // used to end below it (0.401 vs 0.416 at commit c8c3940: yaws and sizes the 2D fit does
  // not pin drifted with the chain). With init's boxes held as evidence and the stature
  // prior measured from the bones it ended above (0.377 vs 0.371, 2026-12-18). With the
  // people at the stature measured on i3DB (2026-12-24) both are 0.370 and the depth
  // 0.1712 m after init, 0.1714 after run: run keeps init's fit, which the 200 noisy
  // scenes of the next test improve on. With the camera weighing a category's objects as
  // one model (CameraInitOptions::same_category_correlation, 2026-12-25; these rooms'
  // objects of a category are all of its mean size) init reaches 0.379 and 0.158 m, run
  // over three seeds 0.383 and 0.153 m; with the tilt move on (2026-12-25) run 0.396 and
  // 0.146 m, where at commit d954efa the move let these right cameras drift. Since the
  // floor holds only the objects it does not support (collision.h, 2026-12-25) run ends
  // at 0.374 and 0.151 m: on these rooms of exact boxes resting on init's exact floor the
  // floor's wall kept them there, and without it they drift by a few centimetres; on the
  // real frames, where neither is exact, the same change gains 0.008-0.018 3D IoU and
  // 9-22 mm of depth (docs/benchmark.md), and the 200 generated scenes of either world
  // move by no more than 0.3 points. With the size prior's Student-t tail (2026-12-25) run
  // ends above init again: 0.385 against 0.379, depth 0.145 against 0.158 m.
  EXPECT_GT(b.iou3d, a.iou3d);
  EXPECT_LT(b.depth, a.depth);
}

// The issue's claim, on the benchmark's kind of input (jittered, missed and false
// detections, noisy keypoints): run improves on init. The published range's 200 scenes:
// on 40 of them the pose gain (4 mm on 200) is within the sample's noise.
TEST(SceneInit, RunImprovesOnInitFromNoisyDetections) {
  EvalSums init_sums, run_sums, loose_sums;
  const SynthOptions synth;
  InferOptions loose;  // the chain alone, without the final contact step
  loose.rest_on_supports = false;
  for (int k = 0; k < 200; ++k) {
    const SynthScene s = generate_scene(synth, k);
    const RunResult run = init_and_infer(s.observations, SceneInitOptions{}, InferOptions{});
    init_sums.merge(evaluate_scene(run.initial, s.truth));
    run_sums.merge(evaluate_scene(run.scene, s.truth));
    loose_sums.merge(evaluate_scene(init_and_infer(s.observations, SceneInitOptions{}, loose).scene, s.truth));
  }
  // Over the detected objects, the set both hold (run's top-down objects are extra).
  const EvalSums::ObjectMeans run_detected = run_sums.detected();
  const double init_2d = init_sums.iou2d.value(), run_2d = run_detected.iou2d.value();
  const double init_3d = init_sums.iou3d.value(), run_3d = run_detected.iou3d.value();
  const double init_depth = init_sums.depth_m.value(), run_depth = run_detected.depth_m.value();
  std::printf("[200 synthetic scenes from noisy detections]  2D IoU  3D IoU  depth (m)  pose 2D (px)  pose 3D (m)\n");
  std::printf("  init   %6.3f  %6.3f  %6.3f  %6.2f  %6.3f\n", init_2d, init_3d, init_depth,
              init_sums.pose2d_px.value(), init_sums.pose3d_m.value());
  std::printf("  run    %6.3f  %6.3f  %6.3f  %6.2f  %6.3f\n", run_2d, run_3d, run_depth, run_sums.pose2d_px.value(),
              run_sums.pose3d_m.value());
  // 0.172 -> 0.182 and 0.547 -> 0.519 m with people at the stature measured on i3DB
  // (2026-12-24; 0.176 -> 0.190 and 0.543 -> 0.506 m with the template adult's).
  EXPECT_GT(run_3d, init_3d + 0.007);
  EXPECT_LT(run_depth, init_depth - 0.02);
  EXPECT_LT(run_sums.pose2d_px.value(), init_sums.pose2d_px.value());
  EXPECT_LT(run_sums.pose3d_m.value(), init_sums.pose3d_m.value());
  // Init fits each box to its detection alone; the chain keeps that fit while it adds
  // support, collision and interactions (0.875 -> 0.872 without the contact step). Exact
  // contact cost 3 points (0.840) while it forced every box onto its parent: a phone the
  // chain left in front of its cabinet dropped out of its own 2D box. With the image cost
  // capped (InferOptions::contact_max_image_cost) it costs 0.003 (0.869). Measured
  // 2026-12-18.
  const double loose_2d = loose_sums.detected().iou2d.value();
  std::printf("  chain  %6.3f  %6.3f  %6.3f  (run without the contact step)\n", loose_2d,
              loose_sums.detected().iou3d.value(), loose_sums.detected().depth_m.value());
  EXPECT_GT(loose_2d, init_2d - 0.005);
  EXPECT_GT(run_2d, loose_2d - 0.01);
  EXPECT_GE(run_3d, loose_sums.detected().iou3d.value());  // 0.192 -> 0.193
}

TEST(SceneInit, DeterministicAndKeepsWhatTheInputHas) {
  const Scene t = make_random_scene(10, 2, 6);
  Scene obs = observations_of(t);
  obs.objects[0].box3d = *t.objects[t.find_object(obs.objects[0].id)].box3d;
  const std::string first = scene_to_json(init_scene(obs, variant()).scene).dump();
  const InitResult again = init_scene(obs, variant());
  EXPECT_EQ(first, scene_to_json(again.scene).dump());
  const YawBox& kept = *again.scene.objects[0].box3d;
  EXPECT_EQ(kept.center, obs.objects[0].box3d->center);
  EXPECT_TRUE(again.report.objects.objects[0].given);
  for (size_t j = 0; j < obs.humans.size(); ++j)
    for (const auto& [label, p] : obs.humans[j].actions) EXPECT_EQ(again.scene.humans[j].actions.at(label), p);
  // Every object has a support relation, and the document reads back.
  for (const SceneObject& o : again.scene.objects) {
    bool related = false;
    for (const SupportRelation& r : again.scene.support) related = related || r.child == o.id;
    EXPECT_TRUE(related) << o.id;
  }
  EXPECT_NO_THROW(parse_scene_json(scene_to_json(again.scene), "init.json"));

  const InferOptions io;
  const std::string run1 = scene_to_json(init_and_infer(obs, variant(), io).scene).dump();
  EXPECT_EQ(run1, scene_to_json(init_and_infer(obs, variant(), io).scene).dump());
}

TEST(SceneInit, RunCarriesWhatItCannotPlace) {
  Scene obs = observations_of(make_office_scene({.with_standing_person = true}));
  SceneObject ghost;  // neither a detection nor a box
  ghost.id = "ghost";
  ghost.label = "chair";
  obs.objects.insert(obs.objects.begin(), ghost);
  SceneHuman unseen;  // no keypoints
  unseen.id = "h9";
  obs.humans.insert(obs.humans.begin(), unseen);
  const RunResult r = init_and_infer(obs, variant(), InferOptions{});
  ASSERT_GE(r.scene.objects.size(), obs.objects.size());
  EXPECT_EQ(r.scene.objects[0].id, "ghost");
  EXPECT_FALSE(r.scene.objects[0].box3d);
  ASSERT_EQ(r.scene.humans.size(), obs.humans.size());
  EXPECT_EQ(r.scene.humans[0].id, "h9");
  EXPECT_FALSE(r.scene.humans[0].pose);
  for (size_t j = 1; j < r.scene.humans.size(); ++j) EXPECT_TRUE(r.scene.humans[j].pose) << r.scene.humans[j].id;
  EXPECT_NO_THROW(parse_scene_json(scene_to_json(r.scene), "out.json"));
}

TEST(SceneInit, BadOptionsThrow) {
  SceneInitOptions o;
  o.objects.yaw_hypotheses = 0;
  EXPECT_THROW(init_scene(observations_of(make_office_scene()), o), std::invalid_argument);
}

// ---- adapters ----

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("holistic_init_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(Adapters, OpenPoseLayoutsDefaultKAndErrors) {
  const fs::path d = temp_dir();
  std::string k18 = "[", k25 = "[";
  for (int i = 0; i < 18; ++i) k18 += (i ? "," : "") + std::to_string(100 + i) + "," + std::to_string(50 + 10 * i) + ",0.9";
  for (int i = 0; i < 25; ++i) k25 += (i ? "," : "") + std::to_string(300 + i) + "," + std::to_string(40 + 9 * i) + ",0.8";
  write_file(d / "pose.json", "{\"people\": [{\"pose_keypoints_2d\": " + k18 + "]}, {\"pose_keypoints_2d\": " + k25 + "]}]}");
  ImportOptions o;
  o.openpose_json = (d / "pose.json").string();
  o.width = 640;
  o.height = 480;
  ImportReport rep;
  const Scene s = import_observations(o, d.string(), &rep);
  ASSERT_EQ(s.humans.size(), 2u);
  EXPECT_EQ(*s.humans[0].keypoint_layout, KeypointLayout::kOpenpose18);
  EXPECT_EQ(*s.humans[1].keypoint_layout, KeypointLayout::kBody25);
  EXPECT_NEAR(s.camera.K(0, 0), 640 / (2 * std::tan(30 * kDeg)), 1e-9);  // the documented default
  bool warned = false;
  for (const std::string& w : rep.warnings) warned = warned || w.find("no intrinsics") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_NO_THROW(parse_scene_json(scene_to_json(s), "obs.json"));

  write_file(d / "bad.json", "{\"people\": [{\"pose_keypoints_2d\": [1, 2, 3]}]}");
  o.openpose_json = (d / "bad.json").string();
  try {
    import_observations(o, d.string(), nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path(), "/people/0/pose_keypoints_2d");
    EXPECT_NE(e.reason().find("54"), std::string::npos);
  }
  o.openpose_json.clear();
  write_file(d / "det.json", "[{\"bbox\": [10, 20, 50], \"class\": \"chair\"}]");
  o.detections_json = (d / "det.json").string();
  try {
    import_observations(o, d.string(), nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path(), "/0/bbox");
  }
  write_file(d / "det.json", "[{\"bbox\": [10, 20, 50, 80], \"class\": \"Couch\"}, {\"bbox\": [1, 2, 3, 4], \"class\": \"spaceship\"}]");
  rep = {};
  const Scene u = import_observations(o, d.string(), &rep);
  ASSERT_EQ(u.objects.size(), 2u);
  EXPECT_EQ(u.objects[0].label, "sofa");  // an alias mapped onto the table
  EXPECT_EQ(u.objects[1].label, "spaceship");
  EXPECT_EQ(u.objects[1].category, CategoryTable::builtin().unknown_index());
  bool unknown_warned = false;
  for (const std::string& w : rep.warnings) unknown_warned = unknown_warned || w.find("spaceship") != std::string::npos;
  EXPECT_TRUE(unknown_warned);
  fs::remove_all(d);
}

// The adapters read counts and sizes as whole numbers within bounds (a float out of an
// integer's range has no defined conversion) and hold a scene to the documented limits.
InputError import_error(const ImportOptions& o, const fs::path& dir) {
  try {
    import_observations(o, dir.string(), nullptr);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return InputError("", "", "");
}

TEST(Adapters, NumbersAreWholeAndCountsBounded) {
  const fs::path d = temp_dir();
  ImportOptions o;
  o.coco_json = (d / "coco.json").string();
  auto coco = [&](const std::string& image, const std::string& category) {
    write_file(d / "coco.json", "{\"images\": [" + image + "], \"categories\": [" + category +
                                    "], \"annotations\": [{\"image_id\": 7, \"category_id\": 62, "
                                    "\"bbox\": [1, 2, 30, 40]}]}");
  };
  coco(R"({"id": 7, "width": 640.0, "height": 480})", R"({"id": 62, "name": "chair"})");
  const Scene ok = import_observations(o, d.string(), nullptr);
  ASSERT_TRUE(ok.image);
  EXPECT_EQ(ok.image->width, 640);
  ASSERT_EQ(ok.objects.size(), 1u);
  coco(R"({"id": 7, "width": 640.5, "height": 480})", R"({"id": 62, "name": "chair"})");
  InputError e = import_error(o, d);
  EXPECT_EQ(e.json_path(), "/images/0/width");
  EXPECT_NE(e.reason().find("whole number"), std::string::npos) << e.what();
  coco(R"({"id": 7, "width": 1e12, "height": 480})", R"({"id": 62, "name": "chair"})");
  EXPECT_EQ(import_error(o, d).json_path(), "/images/0/width");
  coco(R"({"id": 7, "width": 640, "height": -480})", R"({"id": 62, "name": "chair"})");
  EXPECT_EQ(import_error(o, d).json_path(), "/images/0/height");
  coco(R"({"id": 7, "width": 640, "height": 480})", R"({"id": 1e12, "name": "chair"})");
  EXPECT_EQ(import_error(o, d).json_path(), "/categories/0/id");
  coco(R"({"id": 7.5, "width": 640, "height": 480})", R"({"id": 62, "name": "chair"})");
  EXPECT_EQ(import_error(o, d).json_path(), "/images/0/id");

  o = ImportOptions{};
  o.width = 640;
  o.height = 480;
  o.detections_json = (d / "det.json").string();
  std::string det = "[";
  for (int i = 0; i <= kMaxSceneObjects; ++i) det += std::string(i ? ", " : "") + R"({"bbox": [1, 2, 30, 40], "class": "chair"})";
  write_file(d / "det.json", det + "]");
  e = import_error(o, d);
  EXPECT_EQ(e.json_path(), "/" + std::to_string(kMaxSceneObjects));
  EXPECT_NE(e.reason().find("at most 500"), std::string::npos) << e.what();

  o.detections_json.clear();
  o.openpose_json = (d / "pose.json").string();
  std::string k18 = "[";
  for (int i = 0; i < 18; ++i) k18 += (i ? "," : "") + std::to_string(100 + i) + "," + std::to_string(50 + 10 * i) + ",0.9";
  std::string people = "{\"people\": [";
  for (int i = 0; i <= kMaxSceneHumans; ++i) people += std::string(i ? ", " : "") + "{\"pose_keypoints_2d\": " + k18 + "]}";
  write_file(d / "pose.json", people + "]}");
  e = import_error(o, d);
  EXPECT_EQ(e.json_path(), "/people/" + std::to_string(kMaxSceneHumans));

  o.width = kMaxImageSide + 1;
  std::string why;
  EXPECT_FALSE(o.validate(&why));
  fs::remove_all(d);
}

TEST(Adapters, ImageSizeFromPngHeader) {
  const fs::path d = temp_dir();
  const unsigned char png[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                               0, 0, 0x02, 0x80, 0, 0, 0x01, 0xE0, 8, 2};
  write_file(d / "x.png", std::string(reinterpret_cast<const char*>(png), sizeof png));
  int w = 0, h = 0;
  std::string err;
  ASSERT_TRUE(read_image_size((d / "x.png").string(), &w, &h, &err)) << err;
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  EXPECT_FALSE(read_image_size((d / "missing.png").string(), &w, &h, &err));
  fs::remove_all(d);
}

// A JPEG's size is the upright image's: an EXIF orientation of 5..8 (a quarter turn, as
// phones write) swaps width and height, as the photo detectors and OpenCV's reader turn
// the image; 1..4, no EXIF or a broken EXIF block keep the header's.
TEST(Adapters, ImageSizeFromJpegHeaderWithExifOrientation) {
  const fs::path d = temp_dir();
  auto jpeg = [](int orientation, bool little_endian, bool broken) {
    std::string tiff = little_endian ? std::string("II\x2a\0\x08\0\0\0", 8) : std::string("MM\0\x2a\0\0\0\x08", 8);
    auto u16 = [&](int v) {
      return little_endian ? std::string{char(v & 0xFF), char(v >> 8)} : std::string{char(v >> 8), char(v & 0xFF)};
    };
    tiff += u16(1);                                        // one IFD entry
    tiff += u16(0x0112) + u16(3) + (little_endian ? std::string("\x01\0\0\0", 4) : std::string("\0\0\0\x01", 4));
    tiff += u16(orientation) + std::string(2, '\0');
    if (broken) tiff.resize(12);                           // the entry cut off
    const std::string app1 = std::string("Exif\0\0", 6) + tiff;
    std::string out = "\xFF\xD8";
    out += "\xFF\xE1";
    out += char((app1.size() + 2) >> 8);
    out += char((app1.size() + 2) & 0xFF);
    out += app1;
    // SOF0: length 17, precision 8, height 480, width 640, 3 components.
    out += std::string("\xFF\xC0\x00\x11\x08\x01\xE0\x02\x80\x03", 10) + std::string(9, '\x01');
    out += "\xFF\xD9";
    return out;
  };
  for (const auto& [orientation, le, broken, w_expected] :
       {std::tuple{1, true, false, 640}, std::tuple{3, false, false, 640}, std::tuple{6, true, false, 480},
        std::tuple{8, false, false, 480}, std::tuple{6, true, true, 640}, std::tuple{9, true, false, 640}}) {
    write_file(d / "x.jpg", jpeg(orientation, le, broken));
    int w = 0, h = 0;
    std::string err;
    ASSERT_TRUE(read_image_size((d / "x.jpg").string(), &w, &h, &err)) << err;
    EXPECT_EQ(w, w_expected) << orientation << (le ? " II" : " MM") << (broken ? " broken" : "");
    EXPECT_EQ(h, w_expected == 640 ? 480 : 640);
  }
  fs::remove_all(d);
}

TEST(Adapters, Total3dFolderAndInputKinds) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = testing::shared_dir() / "data/total3d-demo/1";
  EXPECT_EQ(detect_input_kind(dir.string()), InputKind::kTotal3dFolder);
  EXPECT_EQ(detect_input_kind((dir / "detections.json").string()), InputKind::kTotal3dDetections);
  EXPECT_EQ(detect_input_kind((testing::shared_dir() / "data/coco-keypoints/test_coco.json").string()), InputKind::kCoco);
  EXPECT_EQ(detect_input_kind((testing::shared_dir() / "data/sunrgbd-samples/label/000001.txt").string()),
            InputKind::kSunrgbdLabel);
  ImportOptions o;
  o.total3d_dir = dir.string();
  const Scene s = import_observations(o, "", nullptr);
  EXPECT_EQ(s.image->width, 730);
  EXPECT_EQ(s.image->height, 530);
  EXPECT_DOUBLE_EQ(s.camera.K(0, 0), 529.5);
  EXPECT_EQ(s.objects.size(), 18u);
  EXPECT_FALSE(s.has_rotation);
}

TEST(Adapters, CocoPeopleAndImageChoice) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = testing::shared_dir() / "data/coco-keypoints";
  ImportOptions o;
  o.coco_json = (dir / "test_coco.json").string();
  EXPECT_THROW(import_observations(o, "", nullptr), InputError);  // four images, none chosen
  o.image = (dir / "000000000785.jpg").string();  // chosen by file name
  ImportReport rep;
  const Scene s = import_observations(o, "", &rep);
  EXPECT_EQ(s.image->width, 640);
  EXPECT_EQ(s.image->height, 425);
  ASSERT_GE(s.humans.size(), 1u);
  EXPECT_EQ(*s.humans[0].keypoint_layout, KeypointLayout::kCoco17);
  ImportOptions r;
  r.coco_json = (dir / "test_coco_det_AP_H_56.json").string();
  r.coco_image_id = 785;
  r.image = o.image;
  rep = {};
  const Scene boxes = import_observations(r, "", &rep);
  EXPECT_TRUE(boxes.humans.empty());  // person boxes without keypoints are no people
  EXPECT_FALSE(rep.warnings.empty());
}

// The issue's SUN RGB-D figure: from the label files' 2D boxes and K alone.
TEST(RealData, SunrgbdCameraAndObjects) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = testing::shared_dir() / "data/sunrgbd-samples";
  double sum_pitch = 0, sum_roll = 0, sum_iou = 0;
  int frames = 0, objects = 0;
  std::printf("[SUN RGB-D samples, 2D boxes and K only]\n");
  for (const char* id : {"000001", "000002", "000003", "000004"}) {
    ImportOptions o;
    o.sunrgbd_calib = (dir / "calib" / (std::string(id) + ".txt")).string();
    o.sunrgbd_label = (dir / "label" / (std::string(id) + ".txt")).string();
    o.image = (dir / "image" / (std::string(id) + ".jpg")).string();
    const Scene obs = import_observations(o, "", nullptr);
    const Scene truth = import_sunrgbd_truth(o.sunrgbd_calib, o.sunrgbd_label, o);
    ASSERT_FALSE(obs.has_rotation);
    // The truth as read projects onto its own 2D labels (they were drawn separately).
    double label_iou = 0;
    for (const SceneObject& t : truth.objects) {
      Rect2 rect;
      ASSERT_TRUE(projected_rect(*t.box3d, truth.camera, truth.image->width, truth.image->height, &rect));
      label_iou += rect_iou(rect, *t.bbox2d);
    }
    EXPECT_GT(label_iou / truth.objects.size(), 0.5) << id;
    const InitResult r = init_scene(obs, variant());
    double tp, tr, ep, er;
    true_angles(truth, &tp, &tr);
    pitch_roll_from_cam_from_world(r.scene.camera.cam_from_world, &ep, &er);
    double iou = 0;
    for (size_t i = 0; i < truth.objects.size(); ++i) iou += iou3d(*r.scene.objects[i].box3d, *truth.objects[i].box3d);
    std::printf("  %s: pitch %6.2f deg (true %6.2f), roll %6.2f deg (true %6.2f), height %.2f m, mean 3D IoU %.3f over %zu\n",
                id, ep / kDeg, tp / kDeg, er / kDeg, tr / kDeg, r.report.camera.height_m, iou / truth.objects.size(),
                truth.objects.size());
    sum_pitch += std::abs(ep - tp) / kDeg;
    sum_roll += std::abs(er - tr) / kDeg;
    sum_iou += iou;
    objects += static_cast<int>(truth.objects.size());
    ++frames;
  }
  std::printf("  mean |pitch error| %.2f deg, mean |roll error| %.2f deg, mean 3D IoU %.3f (%d objects)\n",
              sum_pitch / frames, sum_roll / frames, sum_iou / objects, objects);
  EXPECT_LT(sum_pitch / frames, 10.0);
}

// The issue's Total3D figure: results a person would accept.
TEST(RealData, Total3dDemoIsPlausible) {
  HOLISTIC_REQUIRE_SHARED();
  std::printf("[Total3D demo, run = init + infer]\n");
  for (int k = 1; k <= 3; ++k) {
    ImportOptions o;
    o.total3d_dir = (testing::shared_dir() / "data/total3d-demo" / std::to_string(k)).string();
    const Scene obs = import_observations(o, "", nullptr);
    const RunResult r = init_and_infer(obs, variant(), InferOptions{});
    for (const auto* sp : {&r.initial, &r.scene}) {
      const Scene& s = *sp;
      const YawBox& room = *s.layout;
      double iou = 0, worst_gap = 0, outside = 0;
      int supported = 0;
      for (const SceneObject& obj : s.objects) {
        Rect2 rect;
        projected_rect(*obj.box3d, s.camera, s.image->width, s.image->height, &rect);
        iou += rect_iou(rect, *obj.bbox2d);
        outside += volume_outside(*obj.box3d, room);
        for (const SupportRelation& rel : s.support) {
          if (rel.child != obj.id) continue;
          ++supported;
          double under = room.bottom_z();
          if (rel.parent != "floor" && rel.parent != "wall") under = s.objects[s.find_object(rel.parent)].box3d->top_z();
          if (rel.parent != "wall") worst_gap = std::max(worst_gap, std::abs(obj.box3d->bottom_z() - under));
        }
      }
      const int n = static_cast<int>(s.objects.size());
      std::printf("  %d %s: %d objects, %d with a supporter, worst gap to it %.3f m, volume outside the room "
                  "%.4f m^3, mean 2D IoU %.3f\n",
                  k, sp == &r.initial ? "init" : "run ", n, supported, worst_gap, outside, iou / n);
      EXPECT_EQ(supported, n);
      // Init rests every box on its parent; inference trades a few centimetres of it
      // (support is weighed per metre) against the other terms.
      EXPECT_LT(worst_gap, sp == &r.initial ? 1e-6 : 0.15);
      EXPECT_LT(outside, 0.01);
      EXPECT_GT(iou / n, 0.8);
    }
  }
}

}  // namespace
}  // namespace holistic
