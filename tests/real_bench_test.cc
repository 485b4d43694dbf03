// The real-data benchmark (eval/real_bench.h) on ../shared/data: real i3DB skeletons and
// furniture, the SUN RGB-D samples, the Total3D demo photos. Pins the figures of
// docs/benchmark.md ("Real data") with margins a regression would break.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "eval/real_bench.h"
#include "shared_data.h"

namespace holistic {
namespace {

RealBenchResult bench(bool adult_scale) {
  RealBenchOptions o;
  o.data_dir = testing::shared_dir() / "data";
  o.threads = 2;
  o.i3db.scale_to_adult = adult_scale;
  o.total3d = !adult_scale;
  return run_real_bench(o);
}

const RealBenchResult& real() {
  static const RealBenchResult r = bench(false);
  return r;
}

const RealRoute& route(const std::string& name, const RealBenchResult& r = real()) {
  for (const RealRoute& x : r.routes)
    if (x.name == name) return x;
  throw std::runtime_error("no route " + name);
}

// [group][variant] by name; "all" is the last row.
const std::array<RealMetrics, kNumVariants>& group(const RealRoute& r, const std::string& name) {
  for (size_t g = 0; g < r.groups.size(); ++g)
    if (r.groups[g] == name) return r.metrics[g];
  if (name == "all") return r.metrics.back();
  throw std::runtime_error("no group " + name);
}

TEST(RealBench, CasesComeFromEveryRecordingAndTheSamples) {
  HOLISTIC_REQUIRE_SHARED();
  const RealRoute& p = route("perturbed");
  EXPECT_EQ(p.groups, (std::vector<std::string>{"i3db/Scene04", "i3db/Scene13", "sunrgbd"}));
  EXPECT_EQ(group(p, "i3db/Scene13")[kInitialState].scenes, 12);
  EXPECT_EQ(group(p, "sunrgbd")[kInitialState].scenes, 4);
  std::printf("%s", real_bench_tables(real()).c_str());
}

// Over six noise seeds (1, 101, ..., 501; --seeds 6), where no seed's luck decides; one
// run shared by the tests below.
const RealBenchResult& six_seeds() {
  static const RealBenchResult r = [] {
    RealBenchOptions o;
    o.data_dir = testing::shared_dir() / "data";
    o.threads = 2;
    o.total3d = false;
    o.noise_seeds = 6;
    return run_real_bench(o);
  }();
  return r;
}

// From a 3D detector's start (the truth perturbed), inference improves the 3D on every
// recording: 3D IoU up, depth error down, the 2D fit; and the people. Over six seeds: at
// one seed SUN RGB-D's four photos can tie on depth (seed 1: 0.181 -> 0.185 m).
TEST(RealBench, PerturbedStartImproves3dOnEveryRecording) {
  HOLISTIC_REQUIRE_SHARED();
  const RealRoute& p = route("perturbed", six_seeds());
  for (const std::string g : {"i3db/Scene04", "i3db/Scene13", "sunrgbd", "all"}) {
    const RealMetrics& start = group(p, g)[kInitialState];
    const RealMetrics& full = group(p, g)[kFullModel];
    // Measured (2026-12-25, the floor holding only what it does not support): Scene04
    // 0.333 -> 0.545, Scene13 0.209 -> 0.423, SUN RGB-D 0.349 -> 0.434; depth 0.282 ->
    // 0.198, 0.292 -> 0.202, 0.262 -> 0.220 m (the floor holding every object: 0.528,
    // 0.398, 0.433; 0.206, 0.213, 0.224 m).
    EXPECT_GT(full.iou3d, start.iou3d + 0.07) << g;
    EXPECT_LT(full.depth_m, start.depth_m - 0.02) << g;
    EXPECT_GT(full.iou2d, start.iou2d + 0.25) << g;
  }
  for (const std::string g : {"i3db/Scene04", "i3db/Scene13"})  // 0.386 -> 0.156, 0.381 -> 0.124 m
    EXPECT_LT(group(p, g)[kFullModel].pose3d_m, group(p, g)[kInitialState].pose3d_m - 0.15) << g;
  // Physics helps the objects (3D IoU 0.425 without, depth 0.233 m) and Scene13's people
  // (0.145 m without, 0.124 with). Scene04's skeletons stand 0.5-0.7 m above its
  // furniture's floor (../shared/data/README.md): one floor costs its pose (0.136 m
  // without, 0.156 with).
  const auto& all = group(p, "all");
  EXPECT_GT(all[kFullModel].iou3d, all[kWithoutPhysics].iou3d + 0.02);
  EXPECT_LT(all[kFullModel].depth_m, all[kWithoutPhysics].depth_m - 0.01);
  EXPECT_LT(group(p, "i3db/Scene13")[kFullModel].pose3d_m, group(p, "i3db/Scene13")[kWithoutPhysics].pose3d_m);
}

// Each recording scaled so that its people have the stature prior's size exactly
// (scale_to_adult; the prior is measured on these skeletons, so the factors are 1.013
// and 0.988): inference improves every recording's pose, and from 2D alone places people
// within 0.2 m of their depth at this seed (+0.168 m, +0.128 with the Gaussian size prior
// before 2026-12-25; init +0.30; over six seeds +0.206 with either prior).
TEST(RealBench, AdultScaledI3dbPeopleImproveAndLandAtTheirDepth) {
  HOLISTIC_REQUIRE_SHARED();
  const RealBenchResult r = bench(true);
  const RealRoute& p = route("perturbed", r);
  for (const std::string g : {"i3db/Scene04", "i3db/Scene13", "all"}) {
    const auto& m = group(p, g);
    EXPECT_GT(m[kFullModel].iou3d, m[kInitialState].iou3d + 0.07) << g;
    EXPECT_LT(m[kFullModel].depth_m, m[kInitialState].depth_m - 0.02) << g;
    EXPECT_LT(m[kFullModel].pose3d_m, m[kInitialState].pose3d_m - 0.05) << g;  // all: 0.397 -> 0.289
  }
  const auto& o = group(route("observations", r), "all");
  EXPECT_LT(std::abs(o[kFullModel].root_depth_bias_m), 0.2);
  EXPECT_LT(o[kFullModel].pose3d_m, o[kInitialState].pose3d_m - 0.03);  // 0.406 -> 0.350
  // 3D IoU from 2D alone at this seed 0.239 -> 0.247 (0.250 with the Gaussian size prior;
  // over six seeds, with the photos' lines, 0.251 -> 0.261 against 0.257; a tie, 0.227,
  // while the floor held every object).
  EXPECT_GT(o[kFullModel].iou3d, o[kInitialState].iou3d + 0.005);
}

// Noise seed 1, the default run's figures (docs/benchmark.md): start 0.269 / 0.286 m /
// 0.397 m (3D IoU, depth, pose) -> 0.475 / 0.201 m / 0.143 m; with the floor holding every
// object 0.461 / 0.211 m / 0.178 m, before the tilt move 0.410 / 0.237 m / 0.242 m. Every
// recording's 3D IoU and 2D fit rise: the i3DB recordings' 3D IoU by 0.23 (0.286 ->
// 0.520, 0.207 -> 0.436), SUN RGB-D's four photos by 0.055 at this seed (0.403 -> 0.458;
// 0.479 with the floor holding every object; over six seeds 0.349 -> 0.434 either way,
// PerturbedStartImproves3dOnEveryRecording).
TEST(RealBench, PerturbedSeedOne) {
  HOLISTIC_REQUIRE_SHARED();
  const RealRoute& p = route("perturbed");
  for (const std::string g : {"i3db/Scene04", "i3db/Scene13", "sunrgbd"}) {
    const double gain = g == "sunrgbd" ? 0.05 : 0.2;
    EXPECT_GT(group(p, g)[kFullModel].iou3d, group(p, g)[kInitialState].iou3d + gain) << g;
    EXPECT_GT(group(p, g)[kFullModel].iou2d, group(p, g)[kInitialState].iou2d + 0.25) << g;
  }
  const RealMetrics &start = group(p, "all")[kInitialState], &full = group(p, "all")[kFullModel];
  EXPECT_GT(full.iou3d, 0.45);
  EXPECT_LT(full.depth_m, start.depth_m - 0.05);
  EXPECT_LT(full.pose3d_m, start.pose3d_m - 0.15);
  EXPECT_LT(full.pitch_err_deg, 1.0);  // 2.42 -> 0.45 (1.47 without the tilt move)
}

// Noise seed 1 against w/o HOI: the full model has the better pose (0.162 against 0.181
// m), 3D IoU (0.499 / 0.488) and depth (0.186 / 0.192 m); with the sit prior measured to
// the seat's middle (before 2026-12-25) 0.163 m, 0.4884 and 0.189 m. With the Gaussian size prior
// (before 2026-12-25) w/o HOI led 3D IoU at this seed (0.478 / 0.475); over six seeds it
// still does (PerturbedOverSixNoiseSeeds). Before the tilt move the full model led both
// at this seed (0.410 / 0.405).
TEST(RealBench, PerturbedSeedOneAgainstWithoutHoi) {
  HOLISTIC_REQUIRE_SHARED();
  const auto& all = group(route("perturbed"), "all");
  EXPECT_LT(all[kFullModel].pose3d_m, all[kWithoutHoi].pose3d_m - 0.01);
  EXPECT_GT(all[kFullModel].iou3d, all[kWithoutHoi].iou3d);
  EXPECT_LT(all[kFullModel].depth_m, all[kWithoutHoi].depth_m);
}

// Six seeds: the full model beats the start, w/o physics and w/o HOI on 3D IoU, depth and
// pose (0.4915 / 0.1921 m / 0.129 m against 0.441 / 0.221 m / 0.141 m and 0.4885 /
// 0.1925 m / 0.137 m; the start 0.282 / 0.284 m / 0.384 m). With the sit prior measured
// to the seat's middle (before 2026-12-25) the full model had 0.486 / 0.195 m / 0.132 m
// and w/o HOI led 3D IoU (0.489) and depth (0.192 m): the prior pulled Scene04's couch
// toward sitters who sit ahead of its centre. With the Gaussian size prior 0.475 / 0.204 m /
// 0.134 m, w/o HOI 0.479 / 0.202 m / 0.138 m. w/o HOI had the better pose (0.138 against 0.140 m) until a person
// standing needed a sitting posture to be matched to a seat (inference/relations.cc,
// sitting_posture): Scene04's 00034 stands at the couch labelled `sit`. While the floor
// held every object (docs/benchmark.md, 2026-12-25) the full model had 0.459 / 0.212 m /
// 0.156 m: behind w/o physics on the pose (0.141 m), ahead of w/o HOI (0.166 m).
TEST(RealBench, PerturbedOverSixNoiseSeeds) {
  HOLISTIC_REQUIRE_SHARED();
  const auto& all = group(route("perturbed", six_seeds()), "all");
  EXPECT_EQ(all[kFullModel].scenes, 6 * 28);
  const RealMetrics &start = all[kInitialState], &full = all[kFullModel];
  const RealMetrics &no_hoi = all[kWithoutHoi], &no_physics = all[kWithoutPhysics];
  EXPECT_GT(full.iou3d, start.iou3d + 0.1);
  EXPECT_LT(full.depth_m, start.depth_m - 0.03);
  EXPECT_LT(full.pose3d_m, start.pose3d_m - 0.1);
  EXPECT_GT(full.iou3d, no_physics.iou3d + 0.02);
  EXPECT_LT(full.depth_m, no_physics.depth_m - 0.01);
  EXPECT_GT(full.iou3d, no_hoi.iou3d);
  EXPECT_LT(full.depth_m, no_hoi.depth_m);
  EXPECT_LT(full.pitch_err_deg, 1.0);  // 2.37 -> 0.46 (1.51 without the tilt move)
  EXPECT_LT(full.pose3d_m, no_physics.pose3d_m);
  EXPECT_LT(full.pose3d_m, no_hoi.pose3d_m);
}

// The paper's Table 3 on these frames, over six seeds: the 30 sit interactions (Scene04's
// couch 24, a Scene13 chair 6). With the sit prior measured to the seat's front
// (2026-12-25) the full model places both the sitters and the seat better on both routes:
// from a perturbed start sitters 0.143 -> 0.105 m and seat 3D IoU 0.580 -> 0.606 (with
// the anchor at the seat's middle it gave the seat up, 0.580 -> 0.535, pulling Scene04's
// couch toward sitters who sit up to 0.28 m ahead of its centre); from 2D sitters 0.361
// -> 0.278 m and seat 0.436 -> 0.510 (0.333 m and 0.475 about the seat's middle, and
// with the sit_at edge that init's detected actions matched to Scene04's coffee table
// pulling its top up to elbow height; 0.351 m and 0.493 with the seat's front and that
// edge).
TEST(RealBench, SitInteractionsOverSixNoiseSeeds) {
  HOLISTIC_REQUIRE_SHARED();
  const auto& p = group(route("perturbed", six_seeds()), "all");
  const auto& o = group(route("observations", six_seeds()), "all");
  EXPECT_EQ(p[kFullModel].type_count[kSit], 30);
  EXPECT_EQ(p[kFullModel].type_count[kSitAt], 0);
  EXPECT_LT(p[kFullModel].type_pose3d_m[kSit], p[kWithoutHoi].type_pose3d_m[kSit] - 0.01);
  EXPECT_LT(o[kFullModel].type_pose3d_m[kSit], o[kWithoutHoi].type_pose3d_m[kSit] - 0.05);
  EXPECT_GT(o[kFullModel].type_iou3d[kSit], o[kWithoutHoi].type_iou3d[kSit] + 0.03);
  EXPECT_GT(p[kFullModel].type_iou3d[kSit], p[kWithoutHoi].type_iou3d[kSit] + 0.01);
  // Every row's count is the number of its type's truth interactions; the JSON says the same.
  const nlohmann::json j = real_bench_json(six_seeds());
  EXPECT_EQ(j["routes"]["perturbed"]["all"]["full"]["by_interaction"]["sit"]["n"], 30);
}

// From 2D alone over six noise seeds (no photos' lines here: the tests run without the
// image module): run above init on 3D IoU (0.229 -> 0.246), depth (0.418 -> 0.396 m) and
// the pose (0.428 -> 0.361 m), the camera within 3 degrees, the full model ahead of w/o
// physics on 3D IoU and depth and of both ablations on the pose (w/o HOI 0.385 m); known
// shortfall, strict: people +0.207 m too far (init +0.327). With the sit prior measured
// to the seat's middle and sit_at to the table's centre (before 2026-12-25): 0.246, 0.388
// m, 0.368 m, +0.210 m; with the seat's front but sit_at still to the centre: 0.248,
// 0.387 m, 0.375 m, +0.225 m (docs/benchmark.md). With the Gaussian size prior
// (before 2026-12-25): 0.229 -> 0.242, 0.394 m, 0.368 m, +0.212 m.
// Before init detected the actions ahead of the camera (people without actions left out
// of its evidence): 0.216 -> 0.229, 0.466 -> 0.441 m, 0.466 -> 0.379 m, +0.187 m.
TEST(RealBench, FromObservationsOverSixNoiseSeeds) {
  HOLISTIC_REQUIRE_SHARED();
  const auto& all = group(route("observations", six_seeds()), "all");
  const RealMetrics &init = all[kInitialState], &run = all[kFullModel];
  const RealMetrics &no_hoi = all[kWithoutHoi], &no_physics = all[kWithoutPhysics];
  EXPECT_GT(run.iou3d, init.iou3d + 0.008);
  EXPECT_LT(run.depth_m, init.depth_m - 0.015);
  EXPECT_LT(run.pose3d_m, init.pose3d_m - 0.05);
  EXPECT_LT(run.pitch_err_deg, 3.0);
  EXPECT_LT(run.roll_err_deg, 3.0);
  EXPECT_LT(init.camera_height_err_m, 0.17);  // 0.155; 0.187 with a category's objects counted apart
  EXPECT_GT(run.iou3d, no_physics.iou3d + 0.005);
  EXPECT_LT(run.depth_m, no_physics.depth_m - 0.01);
  EXPECT_LT(run.pose3d_m, no_hoi.pose3d_m);
  EXPECT_LT(run.pose3d_m, no_physics.pose3d_m);
  EXPECT_LT(run.root_depth_bias_m, 0.25);
  EXPECT_GT(run.root_depth_bias_m, 0.1) << "people from 2D now within 0.1 m over six seeds: make it strict";
}

// From 2D alone, run is better than init on 3D IoU, depth and both pose errors, the
// camera within 3 degrees, and the full model beats the ablations.
TEST(RealBench, FromObservationsRunKeepsOrImprovesInit) {
  HOLISTIC_REQUIRE_SHARED();
  const auto& all = group(route("observations"), "all");
  const RealMetrics &init = all[kInitialState], &run = all[kFullModel];
  // Object 3D IoU from 2D alone 0.235 -> 0.250 and depth 0.423 -> 0.395 m (0.224 ->
  // 0.241 and 0.432 -> 0.387 m before init detected the actions ahead of the camera;
  // with an adult's stature prior, a tie: 0.207 -> 0.209).
  EXPECT_GT(run.iou3d, init.iou3d + 0.01);
  EXPECT_LT(run.depth_m, init.depth_m - 0.02);
  // 0.415 -> 0.337 m (0.339 with the sit prior measured to the seat's middle, 0.318 with the
  // Gaussian size prior; over six seeds 0.361 m, 0.368 with either of those).
  EXPECT_LT(run.pose3d_m, init.pose3d_m - 0.07);
  EXPECT_LT(run.pose2d_px, init.pose2d_px);      // 12.6 -> 11.1 px
  EXPECT_LT(run.pitch_err_deg, 3.0);             // 1.59
  EXPECT_LT(run.roll_err_deg, 3.0);              // 2.50
  EXPECT_GT(init.iou3d, 0.19);  // the camera init (robust scale 1 spread): 0.157 before
  // A category's objects weigh as one model in the camera (2026-12-25): height error
  // 0.160 m, 0.192 with each object counted on its own.
  EXPECT_LT(init.camera_height_err_m, 0.18);
  EXPECT_GT(run.iou3d, all[kWithoutPhysics].iou3d);
  // Against w/o HOI at this seed the full model has the better pose (0.337 / 0.365 m; a
  // tie, 0.318 / 0.317 m, with the Gaussian size prior); over six seeds too
  // (FromObservationsOverSixNoiseSeeds: 0.361 / 0.385 m).
  EXPECT_LT(run.pose3d_m, all[kWithoutHoi].pose3d_m - 0.01);
  EXPECT_LT(run.pose3d_m, all[kWithoutPhysics].pose3d_m);
  // Known shortfalls, strict: run gives up 0.9 points of 2D IoU to the priors and physics
  // (0.907 -> 0.903; 0.889 with the Gaussian size prior); people stand +0.165 m too far at
  // this seed (+0.133 with the Gaussian size prior, +0.207 over six with the Student-t and
  // +0.212 with the Gaussian; init +0.303; +0.087 before init detected the actions ahead
  // of the camera, +0.399 with an adult's stature prior), as the camera is placed 0.15 m
  // too high: i3DB's furniture stands 0.87 of SUN RGB-D's heights over the floor its
  // walkers give (docs/benchmark.md).
  EXPECT_LT(run.iou2d, init.iou2d) << "run now keeps the 2D fit: flip";
  EXPECT_LT(run.root_depth_bias_m, 0.2);
  EXPECT_GT(run.root_depth_bias_m, 0.05) << "the people's depth bias is gone: make it strict";
}

// A real detector's jumbled joints (LCR-Net on i3DB Scene13, frame 00252: the right hip
// drawn below the right knee) were best fitted as a person lying along the line of sight,
// placed 0.07 m from the camera and about 1 m above the floor (6.6 m away in truth). A
// placement no body can take is lifted again without its posture: every joint at least
// 0.3 m from the camera, the lowest within 0.8 m of the floor. Over six seeds that took
// init's LCR-Net pose error 0.659 -> 0.526 m (Scene13 0.794 -> 0.529 m), run's 0.729 ->
// 0.581 m; the projected keypoints' figures did not move.
TEST(RealBench, JumbledDetectionIsNotPlacedAtTheCamera) {
  HOLISTIC_REQUIRE_SHARED();
  RealBenchOptions o;
  const std::vector<RealCase> cases =
      i3db_cases(testing::shared_dir() / "data" / "i3db", o.i3db, o.noise, KeypointSource::kDetected, 1);
  int seen = 0;
  for (const RealCase& c : cases) {
    if (c.name != "i3db/Scene13/00252") continue;
    ++seen;
    const InitResult r = init_scene(c.observations, o.init, {});
    ASSERT_TRUE(r.scene.humans.at(0).pose.has_value());
    const double floor_z = r.scene.layout->bottom_z();
    double lowest = INFINITY, nearest = INFINITY;
    for (const Vec3& j : r.scene.humans[0].pose->joints_in_world()) {
      lowest = std::min(lowest, j.z());
      nearest = std::min(nearest, j.norm());
    }
    EXPECT_GE(nearest, 0.3);
    EXPECT_LE(lowest - floor_z, 0.8);
    const auto& person = r.report.humans.people.at(0);
    EXPECT_NE(person.posture, "lie");
    EXPECT_NE(person.note.find("lifted again without lie"), std::string::npos) << person.note;
  }
  EXPECT_EQ(seen, 1);
  const auto& lcr = group(route("observations_lcrnet", six_seeds()), "i3db/Scene13");
  EXPECT_LT(lcr[kInitialState].pose3d_m, 0.6);  // 0.529 (0.794 before)
  EXPECT_LT(lcr[kFullModel].pose3d_m, 0.6);     // 0.531 (0.826 before)
}

// The Total3D demo photos after run: every object rests on the floor, another object or
// a wall within 5 cm, no category is unknown, and the boxes still fit the detections.
TEST(RealBench, Total3dPhotosArePlausible) {
  HOLISTIC_REQUIRE_SHARED();
  ASSERT_EQ(real().total3d.size(), 3u);
  for (const Total3dCheck& c : real().total3d) {
    EXPECT_EQ(c.resting, c.objects) << c.name;
    EXPECT_EQ(c.unknown_category, 0) << c.name;
    EXPECT_GT(c.iou2d_run, 0.9) << c.name;
    EXPECT_LT(c.worst_gap_m, 0.05) << c.name;
    EXPECT_LT(c.outside_m3, 0.01) << c.name;
  }
}

}  // namespace
// Several noise seeds (RealBenchOptions::noise_seeds) report the mean over every (scene,
// seed): the mean of the runs at each seed, as each holds the same scenes.
TEST(RealBench, NoiseSeedsAverageTheRunsOfEachSeed) {
  HOLISTIC_REQUIRE_SHARED();
  RealBenchOptions o;
  o.data_dir = testing::shared_dir() / "data";
  o.threads = 2;
  o.observations = o.total3d = false;
  o.i3db.frames_per_recording = 3;
  o.seed = 7;
  const RealBenchResult one = run_real_bench(o);
  o.seed = 107;
  const RealBenchResult two = run_real_bench(o);
  o.seed = 7;
  o.noise_seeds = 2;
  const RealBenchResult both = run_real_bench(o);
  const RealRoute &a = route("perturbed", one), &b = route("perturbed", two), &m = route("perturbed", both);
  ASSERT_EQ(m.bench.scenes.size(), a.bench.scenes.size() + b.bench.scenes.size());
  EXPECT_EQ(m.bench.scenes.front().name, a.bench.scenes.front().name + "@7");
  EXPECT_EQ(m.bench.scenes.back().name, b.bench.scenes.back().name + "@107");
  for (const std::string g : {"i3db/Scene13", "all"})
    for (int v = 0; v < kNumVariants; ++v) {
      const RealMetrics &x = group(a, g)[v], &y = group(b, g)[v], &z = group(m, g)[v];
      EXPECT_EQ(z.scenes, x.scenes + y.scenes);
      EXPECT_NEAR(z.iou3d, 0.5 * (x.iou3d + y.iou3d), 1e-12) << g << " " << v;
      EXPECT_NEAR(z.depth_m, 0.5 * (x.depth_m + y.depth_m), 1e-12) << g << " " << v;
      EXPECT_NEAR(z.pose3d_m, 0.5 * (x.pose3d_m + y.pose3d_m), 1e-12) << g << " " << v;
    }
  std::string why;
  o.noise_seeds = 0;
  EXPECT_FALSE(o.validate(&why));
}

}  // namespace holistic
