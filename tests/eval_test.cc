// Eval layer: each metric on hand-computed cases, the matching rules, the JSON keys, and
// a small version of the benchmark that checks the directions the paper's tables claim.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/bench.h"
#include "eval/metrics.h"
#include "init/pose_library.h"
#include "scene/categories.h"
#include "synth/generator.h"

namespace holistic {
namespace {

SceneObject object(const std::string& id, const std::string& label, const Vec3& center, const Vec3& size,
                   double yaw = 0) {
  SceneObject o;
  o.id = id;
  o.label = label;
  o.category = CategoryTable::builtin().find(label);
  YawBox b;
  b.center = center;
  b.size = size;
  b.yaw = yaw;
  o.box3d = b;
  return o;
}

// A level camera, f = 100 px, principal point (100, 100), 200 x 200 image.
Scene empty_scene() {
  Scene s;
  s.image = ImageInfo{"", 200, 200};
  s.camera.K << 100, 0, 100, 0, 100, 100, 0, 0, 1;
  s.has_rotation = true;
  return s;
}

TEST(Metrics, ObjectIou3dAndDepthError) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1))};
  pred.objects = {object("a", "chair", Vec3(0.5, 3, 0), Vec3(1, 1, 1))};
  const EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.iou3d.value(), 0.5 / 1.5, 1e-9);                 // half overlaps: 0.5 / (2 - 0.5)
  EXPECT_NEAR(e.depth_m.value(), std::sqrt(9.25) - 3.0, 1e-9);   // |(0.5, 3, 0)| - 3
  EXPECT_EQ(e.matched_id, 1);
}

TEST(Metrics, Iou2dOfTheProjectedBoxClippedToTheImage) {
  Scene truth = empty_scene(), pred = empty_scene();
  // A 0.4 x 0.4 m square facing the camera at 2 m projects to [90, 110] x [90, 110].
  truth.objects = {object("a", "picture", Vec3(0, 2, 0), Vec3(0.4, 1e-9, 0.4))};
  truth.objects[0].bbox2d = Rect2{100, 100, 120, 120};
  pred.objects = truth.objects;
  EXPECT_NEAR(evaluate_scene(pred, truth).iou2d.value(), 100.0 / 700.0, 1e-6);  // 10x10 of 400+400-100
  // At x = 1.9 m it projects to u in [185, 205]: clipped to the image, [185, 200].
  pred.objects[0].box3d->center = Vec3(1.9, 2, 0);
  truth.objects[0].bbox2d = Rect2{185, 90, 200, 110};
  EXPECT_NEAR(evaluate_scene(pred, truth).iou2d.value(), 1.0, 1e-6);
  // Without a 2D box in the truth, its own projection is the reference.
  truth.objects[0].bbox2d.reset();
  truth.objects[0].box3d->center = Vec3(1.9, 2, 0);
  EXPECT_NEAR(evaluate_scene(pred, truth).iou2d.value(), 1.0, 1e-6);
}

SceneHuman person(const std::string& id, const Vec3& pelvis) {
  SceneHuman h;
  h.id = id;
  HumanPose p;
  p.joint_local = pose_template(false, kStand);
  p.pelvis_in_world = pelvis;
  h.pose = p;
  return h;
}

TEST(Metrics, PoseErrorsIn3dAndIn2d) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.humans = {person("h1", Vec3(0, 4, -0.3))};
  pred.humans = {person("h1", Vec3(0.1, 4, -0.3))};  // 10 cm to the side
  EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.pose3d_m.value(), 0.1, 1e-12);
  // Each joint moves by f * 0.1 / depth pixels sideways.
  double px = 0;
  for (const Vec3& j : truth.humans[0].pose->joints_in_world()) px += 100 * 0.1 / j.y();
  EXPECT_NEAR(e.pose2d_px.value(), px / kNumJoints, 1e-9);
  // Scaled about the camera: same pixels, every joint 10 % further.
  HumanPose far = *truth.humans[0].pose;
  far.pelvis_in_world *= 1.1;
  far.scale = 1.1;
  pred.humans[0].pose = far;
  e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.pose2d_px.value(), 0.0, 1e-9);
  double d = 0;
  for (const Vec3& j : truth.humans[0].pose->joints_in_world()) d += 0.1 * j.norm();
  EXPECT_NEAR(e.pose3d_m.value(), d / kNumJoints, 1e-9);
}

TEST(Metrics, MissRatePerInteractionType) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("c1", "chair", Vec3(0, 3, -1), Vec3(0.5, 0.5, 0.8)),
                   object("cup", "cup", Vec3(0.5, 3, -0.3), Vec3(0.08, 0.08, 0.1)),
                   object("ph", "phone", Vec3(-0.5, 3, 0.2), Vec3(0.07, 0.15, 0.01))};
  truth.humans = {person("h1", Vec3(0, 3, -0.5)), person("h2", Vec3(-1, 3, -0.4))};
  truth.hoi = {{"h1", "sit", "c1"}, {"h1", "hold", "cup"}, {"h2", "call", "ph"}};
  pred.objects = {truth.objects[0]};  // the chair only; the cup and the phone were missed
  pred.humans = truth.humans;
  const EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.miss.value(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(e.type_miss[kSit].value(), 0.0);
  EXPECT_EQ(e.type_miss[kHold].value(), 1.0);
  EXPECT_EQ(e.type_miss[kCall].value(), 1.0);
  EXPECT_EQ(e.type_miss[kRead].n, 0);
  EXPECT_NEAR(e.type_iou3d[kSit].value(), 1.0, 1e-9);
  EXPECT_EQ(e.type_iou3d[kHold].n, 0);  // a missed object has no IoU
  EXPECT_NEAR(e.type_pose3d_m[kHold].value(), 0.0, 1e-12);
}

TEST(Metrics, PhysicalViolationAndCollisionVolume) {
  Scene truth = empty_scene(), pred = empty_scene();
  YawBox room;
  room.center = Vec3(0, 3, 0);
  room.size = Vec3(6, 6, 3);  // floor at -1.5
  truth.layout = pred.layout = room;
  truth.objects = {object("desk", "desk", Vec3(0, 3, -1.125), Vec3(1.2, 0.6, 0.75)),
                   object("lap", "laptop", Vec3(0, 3, -0.65), Vec3(0.3, 0.2, 0.2)),
                   object("pic", "picture", Vec3(0, 5.98, 0), Vec3(0.6, 0.04, 0.5))};
  truth.support = {{"desk", "floor"}, {"lap", "desk"}, {"pic", "wall"}};
  pred.objects = truth.objects;
  pred.objects[0].box3d->center.z() += 0.05;  // desk floats 5 cm
  pred.objects[1].box3d->center.z() += 0.15;  // laptop 10 cm above the (raised) desk top
  EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.violation_m.value(), (0.05 + 0.10) / 2, 1e-9);  // walls are not counted
  EXPECT_EQ(e.violation_m.n, 2);
  EXPECT_NEAR(e.collision_m3.value(), 0.0, 1e-12);
  // Two chairs overlapping by half: 0.5 m^3. A laptop sunk into the desk does not count
  // (a desk is a container).
  pred.objects.push_back(object("x1", "chair", Vec3(2, 3, 0), Vec3(1, 1, 1)));
  pred.objects.push_back(object("x2", "chair", Vec3(2.5, 3, 0), Vec3(1, 1, 1)));
  pred.objects[1].box3d->center.z() = -0.75;
  e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.collision_m3.value(), 0.5, 1e-9);
}

TEST(Metrics, PeopleCollideOnlyWithObjectsTheyDoNotInteractWith) {
  Scene truth = empty_scene();
  SceneHuman h = person("h1", Vec3(0, 3, -0.5));
  truth.humans = {h};
  // A box around the torso: the person's own chair, then a stranger's.
  truth.objects = {object("c1", "chair", Vec3(0, 3, -0.2), Vec3(0.4, 0.4, 0.4))};
  truth.hoi = {{"h1", "sit", "c1"}};
  EXPECT_NEAR(evaluate_scene(truth, truth).collision_m3.value(), 0.0, 1e-12);
  truth.hoi.clear();
  EXPECT_GT(evaluate_scene(truth, truth).collision_m3.value(), 0.01);
}

TEST(Metrics, LayoutIouAndCameraErrors) {
  Scene truth = empty_scene(), pred = empty_scene();
  YawBox room;
  room.center = Vec3(0, 3, 0);
  room.size = Vec3(4, 4, 3);
  truth.layout = room;
  room.center.x() += 1.0;
  pred.layout = room;
  truth.camera.cam_from_world = cam_from_world_from_pitch_roll(-0.1, 0.02);
  pred.camera.cam_from_world = cam_from_world_from_pitch_roll(-0.2, 0.0);
  const EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.layout_iou.value(), 3.0 / 5.0, 1e-9);  // 3 m of 4 overlap: 36 / (48 + 48 - 36)
  EXPECT_NEAR(e.pitch_err_deg.value(), 0.1 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(e.roll_err_deg.value(), 0.02 * 180 / M_PI, 1e-9);
  // The floor, 1.5 m below the camera in both: no height error.
  EXPECT_NEAR(e.camera_height_err_m.value(), 0.0, 1e-12);
  pred.layout->center.z() -= 0.2;  // the floor 0.2 m lower: the camera 0.2 m too high
  const EvalSums lower = evaluate_scene(pred, truth);
  EXPECT_NEAR(lower.camera_height_bias_m.value(), 0.2, 1e-12);
  EXPECT_NEAR(lower.camera_height_err_m.value(), 0.2, 1e-12);
  // Without a predicted rotation there is no camera error to report.
  pred.has_rotation = false;
  EXPECT_EQ(evaluate_scene(pred, truth).pitch_err_deg.n, 0);
}

TEST(Metrics, DepthAndPelvisBiasesAreSignedDistancesFromTheCamera) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1))};
  pred.objects = {object("a", "chair", Vec3(0, 4, 0), Vec3(1, 1, 1))};  // 1 m too far
  truth.humans = {person("h1", Vec3(3, 4, 0))};                          // pelvis 5 m away
  pred.humans = {person("h1", Vec3(0.6, 0.8, 0))};                       // 1 m, 4.4 m off
  const EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.depth_bias_m.value(), 1.0, 1e-9);
  EXPECT_NEAR(e.depth_m.value(), 1.0, 1e-9);
  EXPECT_NEAR(e.root_depth_bias_m.value(), 1.0 - 5.0, 1e-9);  // too near
  EXPECT_NEAR(e.root_err_m.value(), std::hypot(2.4, 3.2), 1e-9);
}

TEST(Matching, AssignmentOn3dIouIsOptimalNotGreedy) {
  // Unit cubes on a line; IoU of an overlap o is o / (2 - o). T1-P1 is the best pair
  // (0.5) but T1-P2 (0.45) with T2-P1 (0.45) is the better assignment.
  const double o5 = 2.0 / 3.0, o45 = 2 * 0.45 / 1.45;
  Scene truth = empty_scene(), pred = empty_scene();
  const Vec3 one(1, 1, 1);
  truth.objects = {object("t1", "box", Vec3(0, 5, 0), one), object("t2", "box", Vec3(1 - o5 + 1 - o45, 5, 0), one)};
  pred.objects = {object("p1", "box", Vec3(1 - o5, 5, 0), one), object("p2", "box", Vec3(-(1 - o45), 5, 0), one)};
  const SceneMatching m = match_scenes(pred, truth, {});
  EXPECT_EQ(m.object_of_truth[0], 1);
  EXPECT_EQ(m.object_of_truth[1], 0);
  EXPECT_EQ(m.object_kind[0], MatchKind::kIou);
  EXPECT_EQ(evaluate_scene(pred, truth).matched_iou, 2);
}

TEST(Matching, IdsFirstThenIouThenCentreDistanceForThinObjects) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1)),
                   object("ph", "phone", Vec3(1, 3, 0), Vec3(0.07, 0.15, 0.01)),
                   object("b", "table", Vec3(-2, 3, 0), Vec3(1, 1, 1))};
  pred.objects = {object("b", "table", Vec3(0.1, 3, 0), Vec3(1, 1, 1)),    // id b, though it overlaps a
                  object("td1", "cup", Vec3(1.1, 3, 0.05), Vec3(0.08, 0.08, 0.1)),  // near the phone
                  object("td2", "chair", Vec3(1.0, 3.25, 0), Vec3(0.05, 0.05, 0.05))};  // not small
  const SceneMatching m = match_scenes(pred, truth, {});
  EXPECT_EQ(m.object_of_truth[2], 0);
  EXPECT_EQ(m.object_kind[2], MatchKind::kId);
  EXPECT_EQ(m.object_of_truth[1], 1);  // the cup: small like the phone, 0.11 m away
  EXPECT_EQ(m.object_kind[1], MatchKind::kDistance);
  EXPECT_EQ(m.object_of_truth[0], -1);  // the chair-labelled box lies inside no chair
  EvalOptions strict;
  strict.match_radius_m = 0.05;
  EXPECT_EQ(match_scenes(pred, truth, strict).object_of_truth[1], -1);
  // People without shared ids: assignment on mean joint distance, within 1 m.
  truth.humans = {person("h1", Vec3(0, 4, 0)), person("h2", Vec3(2, 4, 0))};
  pred.humans = {person("x", Vec3(2.2, 4, 0)), person("y", Vec3(0.1, 4, 0)), person("z", Vec3(9, 4, 0))};
  const SceneMatching mh = match_scenes(pred, truth, {});
  EXPECT_EQ(mh.human_of_truth[0], 1);
  EXPECT_EQ(mh.human_of_truth[1], 0);
}

TEST(Metrics, JsonHasExactlyTheIssuesKeysAndNullForTheUnmeasured) {
  Scene truth = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1))};
  const nlohmann::json j = summary_json(evaluate_scene(truth, truth));
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"camera_height_bias_m", "camera_height_err_m", "collision_m3",
                                            "depth_bias_m", "depth_detected_m", "depth_m", "iou2d", "iou2d_detected",
                                            "iou3d", "iou3d_detected", "layout_iou", "miss_rate", "objects_top_down",
                                            "pitch_err_deg", "pose2d_px", "pose3d_m", "roll_err_deg", "root_depth_bias_m",
                                            "root_err_m", "violation_m"}));
  EXPECT_NEAR(j["iou3d"].get<double>(), 1.0, 1e-9);  // a fraction, not a percentage
  EXPECT_TRUE(j["pose3d_m"].is_null());
  EXPECT_TRUE(j["layout_iou"].is_null());
  EXPECT_NE(summary_table(evaluate_scene(truth, truth)).find("1 by id"), std::string::npos);
}

TEST(Metrics, TopDownObjectsAreScoredApartFromTheDetectedOnes) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1)), object("b", "cup", Vec3(2, 3, 0), Vec3(1, 1, 1))};
  pred.objects = {truth.objects[0], object("td1", "cup", Vec3(2.5, 3, 0), Vec3(1, 1, 1))};
  pred.objects[1].source = "top_down";
  const EvalSums e = evaluate_scene(pred, truth);
  EXPECT_NEAR(e.iou3d.value(), (1 + 1.0 / 3.0) / 2, 1e-9);  // both matches
  EXPECT_NEAR(e.top_down_iou3d.value(), 1.0 / 3.0, 1e-9);   // the top-down one
  EXPECT_NEAR(e.detected().iou3d.value(), 1.0, 1e-9);
  EXPECT_EQ(e.detected().iou2d.n, 1);
  EXPECT_NEAR(e.detected().depth_m.value(), 0.0, 1e-12);
  const nlohmann::json j = summary_json(e);
  EXPECT_NEAR(j["iou3d_detected"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(j["objects_top_down"].get<long>(), 1);
}

TEST(Metrics, SumsMergePerObjectNotPerScene) {
  Scene truth = empty_scene(), pred = empty_scene();
  truth.objects = {object("a", "chair", Vec3(0, 3, 0), Vec3(1, 1, 1))};
  pred.objects = truth.objects;
  EvalSums s = evaluate_scene(pred, truth);  // IoU 1, one object
  truth.objects.push_back(object("b", "chair", Vec3(3, 3, 0), Vec3(1, 1, 1)));
  pred.objects.push_back(object("b", "chair", Vec3(3.5, 3, 0), Vec3(1, 1, 1)));
  truth.objects.push_back(object("c", "chair", Vec3(-3, 3, 0), Vec3(1, 1, 1)));
  pred.objects.push_back(object("c", "chair", Vec3(-3.5, 3, 0), Vec3(1, 1, 1)));
  s.merge(evaluate_scene(pred, truth));  // IoUs 1, 1/3, 1/3
  EXPECT_EQ(s.scenes, 2);
  EXPECT_NEAR(s.iou3d.value(), (1 + 1 + 2.0 / 3.0) / 4, 1e-9);
}

// --- The benchmark, small: the first 20 scenes of the published range (seeds 1..20). ---

BenchResult small_bench(int count, int threads) {
  BenchOptions o;
  o.threads = threads;
  const SynthOptions synth;  // seed 1
  return run_bench(count, [&](int k) {
    SynthScene s = generate_scene(synth, k);
    return BenchCase{s.name, std::move(s.initial), std::move(s.truth)};
  }, o);
}

const BenchResult& bench20() {
  static const BenchResult r = small_bench(20, 2);
  return r;
}

// Pooled over every interaction type (Table 3's last row).
Mean pooled(const std::array<Mean, kNumInteractions>& per_type) {
  Mean m;
  for (const Mean& t : per_type) m.merge(t);
  return m;
}

TEST(Bench, FullModelBeatsItsInitialStateOnTables1And2) {
  const EvalSums& init = bench20().total[kInitialState];
  const EvalSums& full = bench20().total[kFullModel];
  std::cout << bench_tables(bench20());
  // Over the detected objects, which both states hold (top-down ones only the result has).
  EXPECT_GT(full.detected().iou2d.value(), init.iou2d.value());
  EXPECT_GT(full.detected().iou3d.value(), init.iou3d.value());
  EXPECT_LT(full.pose2d_px.value(), init.pose2d_px.value());
  EXPECT_LT(full.pose3d_m.value(), init.pose3d_m.value());
  EXPECT_LT(full.detected().depth_m.value(), init.depth_m.value());
}

// On the published range's 200 scenes (251 interactions): 17 interactions, as in seeds
// 1..20, are too few for the object IoU (there w/o HOI led 48.8 to 48.2 % on 2026-12-18,
// against 36.0 to 35.6 % over the 200).
TEST(Bench, InteractionsHelpInteractedObjectsAndInteractingPeople) {
  static const BenchResult bench200 = small_bench(200, 2);
  const EvalSums& full = bench200.total[kFullModel];
  const EvalSums& no_hoi = bench200.total[kWithoutHoi];
  ASSERT_GE(full.miss.n, 200);  // 251 interactions in seeds 1..200
  EXPECT_GT(pooled(full.type_iou3d).value(), pooled(no_hoi.type_iou3d).value());
  EXPECT_LT(full.miss.value(), no_hoi.miss.value());
  EXPECT_LT(pooled(full.type_pose3d_m).value(), pooled(no_hoi.type_pose3d_m).value());
  // w/o HOI samples nothing top-down.
  EXPECT_EQ(no_hoi.matched_distance, 0);
}

TEST(Bench, PhysicsReducesViolationAndCollision) {
  const EvalSums& full = bench20().total[kFullModel];
  const EvalSums& no_phy = bench20().total[kWithoutPhysics];
  EXPECT_GT(no_phy.violation_m.value(), full.violation_m.value());
  EXPECT_GT(no_phy.collision_m3.value(), full.collision_m3.value());
}

TEST(Bench, ResultsDoNotDependOnTheNumberOfThreads) {
  nlohmann::json one = bench_json(small_bench(4, 1)), two = bench_json(small_bench(4, 2));
  for (nlohmann::json* j : {&one, &two}) {
    j->erase("seconds");
    j->erase("threads");
    j->erase("scenes_per_second");
  }
  EXPECT_EQ(one.dump(), two.dump());
  EXPECT_EQ(one["scenes"], 4);
}

TEST(Bench, OptionsValidate) {
  BenchOptions o;
  std::string why;
  EXPECT_TRUE(o.validate(&why)) << why;
  o.threads = 0;
  EXPECT_FALSE(o.validate(&why));
  o = BenchOptions{};
  o.infer.downhill_probability = 2;
  EXPECT_FALSE(o.validate(&why));
  EXPECT_THROW(run_bench(1, [](int) { return BenchCase{}; }, o), std::invalid_argument);
}

}  // namespace
}  // namespace holistic
