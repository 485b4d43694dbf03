// The action detector and its training: features and the MLP against hand computation,
// backpropagation against numeric derivatives, deterministic training per seed, the
// shipped weights reproduced by their recipe, held-out synthetic accuracy; and the
// figures on the real i3DB recordings (skipped without ../shared): the 3D pose error of
// init_humans from LCR-Net 2D poses and the detector's accuracy on labelled frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "init/action_detector.h"
#include "init/human_init.h"
#include "learn/action_training.h"
#include "learn/i3db.h"
#include "learn/i3db_scene.h"
#include "learn/i3db_eval.h"
#include "shared_data.h"

namespace holistic {
namespace {

// ---- Features and forward pass -------------------------------------------------------

TEST(ActionFeatures, ByHand) {
  // Pelvis at (100, 200), head top at (100, 100), right ankle at (80, 300): extent 200 px
  // (the vertical span), so the head top is at (0, -0.5) and the ankle at (-0.1, 0.5).
  Keypoints2 kp;
  kp.uv[kPelvis] = Vec2(100, 200);
  kp.uv[kHeadTop] = Vec2(100, 100);
  kp.uv[kRightAnkle] = Vec2(80, 300);
  kp.confidence[kPelvis] = kp.confidence[kHeadTop] = kp.confidence[kRightAnkle] = 0.9;
  kp.uv[kLeftWrist] = Vec2(1000, 1000);  // not seen: ignored
  const Eigen::VectorXd f = action_features(kp);
  ASSERT_EQ(f.size(), kActionFeatures);
  EXPECT_DOUBLE_EQ(f[3 * kHeadTop], 0.0);
  EXPECT_DOUBLE_EQ(f[3 * kHeadTop + 1], -0.5);
  EXPECT_DOUBLE_EQ(f[3 * kRightAnkle], -0.1);
  EXPECT_DOUBLE_EQ(f[3 * kRightAnkle + 1], 0.5);
  EXPECT_DOUBLE_EQ(f[3 * kRightAnkle + 2], 1.0);
  EXPECT_DOUBLE_EQ(f[3 * kLeftWrist + 2], 0.0);
  EXPECT_DOUBLE_EQ(f[3 * kLeftWrist], 0.0);
  EXPECT_DOUBLE_EQ(f.sum(), 0.0 - 0.5 - 0.1 + 0.5 + 3.0);  // pelvis (0, 0, 1) included
}

TEST(ActionMlp, ForwardByHand) {
  // 2 -> 2 (ReLU) -> 1 (sigmoid): x = (1, -2); hidden = relu((1*1 + 1*-2 + 0.5,
  // 2*1 + 0*-2 - 1)) = relu(-0.5, 1) = (0, 1); out = sigmoid(3*0 - 1*1 + 1) = 0.5.
  ActionMlp mlp;
  MlpLayer a{Eigen::MatrixXd(2, 2), Eigen::VectorXd(2)}, b{Eigen::MatrixXd(1, 2), Eigen::VectorXd(1)};
  a.w << 1, 1, 2, 0;
  a.b << 0.5, -1;
  b.w << 3, -1;
  b.b << 1;
  mlp.layers = {a, b};
  Eigen::MatrixXd x(2, 1);
  x << 1, -2;
  EXPECT_DOUBLE_EQ(mlp.forward(x)(0, 0), 0.5);
  // BCE of p = 0.5 against y = 1 is log 2.
  Eigen::MatrixXd y(1, 1);
  y << 1;
  EXPECT_NEAR(mlp_bce(mlp, x, y, nullptr), std::log(2.0), 1e-12);
  // The JSON round trip keeps the network.
  const ActionMlp back = ActionMlp::from_json(mlp.to_json());
  EXPECT_DOUBLE_EQ(back.forward(x)(0, 0), 0.5);
}

TEST(ActionMlp, BackpropagationMatchesNumericGradient) {
  Rng rng(3);
  ActionMlp mlp;
  const std::array<int, 4> sizes = {5, 4, 3, 2};
  for (int l = 0; l < 3; ++l) {
    MlpLayer layer{Eigen::MatrixXd(sizes[l + 1], sizes[l]), Eigen::VectorXd(sizes[l + 1])};
    for (int i = 0; i < layer.w.size(); ++i) layer.w.data()[i] = rng.normal();
    for (int i = 0; i < layer.b.size(); ++i) layer.b[i] = 0.3 * rng.normal();
    mlp.layers.push_back(layer);
  }
  Eigen::MatrixXd x(5, 7), y(2, 7);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  for (int i = 0; i < y.size(); ++i) y.data()[i] = rng.uniform() < 0.5 ? 0.0 : 1.0;
  std::vector<MlpLayer> grad;
  mlp_bce(mlp, x, y, &grad);
  double worst = 0;
  for (int l = 0; l < 3; ++l) {
    for (int i = 0; i < mlp.layers[l].w.size(); ++i) {
      ActionMlp p = mlp, m = mlp;
      p.layers[l].w.data()[i] += 1e-6;
      m.layers[l].w.data()[i] -= 1e-6;
      const double num = (mlp_bce(p, x, y, nullptr) - mlp_bce(m, x, y, nullptr)) / 2e-6;
      worst = std::max(worst, std::abs(num - grad[l].w.data()[i]));
    }
    for (int i = 0; i < mlp.layers[l].b.size(); ++i) {
      ActionMlp p = mlp, m = mlp;
      p.layers[l].b[i] += 1e-6;
      m.layers[l].b[i] -= 1e-6;
      const double num = (mlp_bce(p, x, y, nullptr) - mlp_bce(m, x, y, nullptr)) / 2e-6;
      worst = std::max(worst, std::abs(num - grad[l].b[i]));
    }
  }
  EXPECT_LT(worst, 1e-7);
}

// ---- Training --------------------------------------------------------------------------

ActionTrainOptions small_options(std::uint64_t seed) {
  ActionTrainOptions o;
  o.seed = seed;
  o.data.samples = 3000;
  o.epochs = 3;
  o.hidden = 16;
  return o;
}

TEST(ActionTraining, DeterministicPerSeed) {
  const ActionTrainResult a = train_actions(small_options(5), {});
  const ActionTrainResult b = train_actions(small_options(5), {});
  const ActionTrainResult c = train_actions(small_options(6), {});
  ASSERT_EQ(a.mlp.layers.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(a.mlp.layers[l].w, b.mlp.layers[l].w);
    EXPECT_EQ(a.mlp.layers[l].b, b.mlp.layers[l].b);
  }
  EXPECT_NE(a.mlp.layers[0].w, c.mlp.layers[0].w);
  EXPECT_EQ(action_weights_text(a.mlp, small_options(5), {}), action_weights_text(b.mlp, small_options(5), {}));
  // Training lowers the loss.
  EXPECT_LT(a.epoch_loss.back(), a.epoch_loss.front());
}

TEST(ActionTraining, OptionsValidate) {
  ActionTrainOptions o;
  std::string e;
  EXPECT_TRUE(o.validate(&e));
  o.final_learning_rate = 1.0;
  EXPECT_FALSE(o.validate(&e));
  o = {};
  o.data.posture_weight.fill(0);
  EXPECT_FALSE(o.validate(&e));
}

TEST(ActionDetector, ShippedWeightsLoad) {
  const ActionDetector& d = ActionDetector::builtin();
  ASSERT_TRUE(d.ready()) << "data/action_mlp.json is a placeholder: run holistic train actions";
  EXPECT_EQ(d.mlp().inputs(), kActionFeatures);
  EXPECT_EQ(d.mlp().outputs(), kNumActions);
  EXPECT_EQ(d.meta().at("format"), "holistic-action-mlp/1");
}

// The binary carries data/action_mlp.json (cmake/EmbedData.cmake: the layers as plain
// arrays, the rest as CBOR): every weight, bias and meta field as the file has it, bit
// for bit.
TEST(ActionDetector, TheBuiltInWeightsAreTheShippedFile) {
  std::ifstream in(std::string(HOLISTIC_SOURCE_DIR) + "/data/action_mlp.json");
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const ActionDetector file = ActionDetector::from_json_text(text);
  const ActionDetector& d = ActionDetector::builtin();
  ASSERT_EQ(d.mlp().layers.size(), file.mlp().layers.size());
  for (size_t k = 0; k < d.mlp().layers.size(); ++k) {
    EXPECT_TRUE(d.mlp().layers[k].w == file.mlp().layers[k].w) << "layer " << k;
    EXPECT_TRUE(d.mlp().layers[k].b == file.mlp().layers[k].b) << "layer " << k;
  }
  EXPECT_EQ(d.meta(), file.meta());
}

// The held-out views come from another stream than training's (seed + 1000003 is what
// `train actions` reports; this test draws from yet another).
std::vector<ActionSample> heldout(int n, std::uint64_t seed) {
  ActionDataOptions o;
  o.samples = n;
  Rng rng(seed);
  return make_library_samples(o, rng);
}

TEST(ActionDetector, ClassifiesHeldOutSyntheticPostures) {
  const ActionDetector& d = ActionDetector::builtin();
  ASSERT_TRUE(d.ready());
  const ActionEvaluation e = evaluate_actions(d, heldout(4000, 424242));
  std::printf("[actions] held-out synthetic: posture accuracy %.3f (5 postures, chance ~0.25), "
              "label accuracy %.3f, n=%d\n",
              e.posture_accuracy, e.label_accuracy, e.n);
  for (int t = 0; t < kNumPostures; ++t) {
    std::printf("[actions]   %-5s ->", std::string(posture_name(static_cast<Posture>(t))).c_str());
    for (int p = 0; p < kNumPostures; ++p) std::printf(" %5d", e.confusion[t][p]);
    std::printf("\n");
  }
  // Sit vs stand vs walk (arg max of those three outputs on those samples): well above
  // the 1/3 of chance overall and for each.
  std::array<int, 3> right{}, total{};
  const std::array<Action, 3> three = {kSit, kStand, kWalk};
  for (const ActionSample& s : heldout(4000, 424242)) {
    const int truth = s.posture == Posture::kSit ? 0 : s.posture == Posture::kStand ? 1 : s.posture == Posture::kWalk ? 2 : -1;
    if (truth < 0) continue;
    const auto p = d.detect(s.keypoints);
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (p[three[k]] > p[three[best]]) best = k;
    ++total[truth];
    right[truth] += best == truth;
  }
  const double overall = static_cast<double>(right[0] + right[1] + right[2]) / (total[0] + total[1] + total[2]);
  std::printf("[actions] held-out synthetic sit/stand/walk: %.3f (sit %d/%d, stand %d/%d, walk %d/%d)\n", overall,
              right[0], total[0], right[1], total[1], right[2], total[2]);
  EXPECT_GT(overall, 0.75);
  for (int k = 0; k < 3; ++k) EXPECT_GT(static_cast<double>(right[k]) / total[k], 0.55) << action_name(three[k]);
  EXPECT_GT(e.posture_accuracy, 0.7);
}

TEST(ActionDetector, ShippedWeightsAreReproducedByTheirRecipe) {
  // The shipped file records its training options; retraining from them must give the
  // same file (this is `holistic train actions -o data/action_mlp.json`).
  const ActionDetector& d = ActionDetector::builtin();
  ASSERT_TRUE(d.ready());
  const nlohmann::json& t = d.meta().at("training");
  if (!d.meta().at("metrics").at("real_sources").empty()) GTEST_SKIP() << "weights trained with real data";
  ActionTrainOptions o;
  o.update_from_json(t);
  EXPECT_EQ(o.to_json(), t);
  const ActionTrainResult r = train_actions(o, {});
  const ActionMlp rounded = ActionMlp::from_json(r.mlp.to_json());
  double worst = 0;
  for (size_t l = 0; l < rounded.layers.size(); ++l)
    worst = std::max(worst, (rounded.layers[l].w - d.mlp().layers[l].w).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-5);
}

// ---- Real data: i3DB -------------------------------------------------------------------

std::filesystem::path i3db(const char* scene) { return testing::shared_dir() / "data" / "i3db" / scene; }

TEST(I3db, LoadsAndFitsTheFloor) {
  HOLISTIC_REQUIRE_SHARED();
  const I3dbSequence s13 = load_i3db(i3db("Scene13"));
  EXPECT_EQ(s13.frames.size(), 540u);
  EXPECT_NEAR(s13.K(0, 0), 1955.464, 1e-3);
  int agree = 0;
  for (const I3dbFrame& f : s13.frames) agree += f.gt_2d_median_px <= 60;
  EXPECT_GT(agree, 480);  // the README: 93 % within 60 px
  const I3dbFloor fl = estimate_i3db_floor(s13);
  std::printf("[i3db] Scene13 floor from GT ankles: camera %.3f m above the floor, pitch %.2f deg, "
              "roll %.2f deg, ankle rms %.3f m (%d points); GT json ground y %.3f\n",
              -fl.floor_z, fl.pitch_rad * 180 / M_PI, fl.roll_rad * 180 / M_PI, fl.rms_m, fl.points,
              s13.ground_y);
  EXPECT_LT(fl.floor_z, -0.3);
  EXPECT_GT(fl.floor_z, -3.0);
  const I3dbSequence s04 = load_i3db(i3db("Scene04"));
  EXPECT_EQ(s04.frames.size(), 115u);
}

void print_errors(const char* what, const I3dbPoseErrors& e) {
  std::printf("[i3db] %s: n=%d MPJPE %.3f m (median %.3f), root-relative %.3f m, pelvis %.3f m, "
              "depth bias %+.3f m, residual %.1f px\n",
              what, e.frames, e.mpjpe_m, e.median_mpjpe_m, e.root_relative_m, e.pelvis_m, e.depth_bias_m,
              e.fit_residual_px);
}

TEST(I3db, PoseErrorFromLcrNet2dScene13) {
  // The quoted figure: Scene13, world frame from the floor fitted to the GT ankles.
  HOLISTIC_REQUIRE_SHARED();
  const I3dbSequence s = load_i3db(i3db("Scene13"));
  const I3dbFloor fl = estimate_i3db_floor(s);
  I3dbPoseOptions o;
  const I3dbPoseErrors all = evaluate_i3db_poses(s, fl, o);
  print_errors("Scene13 all frames, actions detected", all);
  o.max_disagreement_px = 60;
  const I3dbPoseErrors agree = evaluate_i3db_poses(s, fl, o);
  print_errors("Scene13 agreeing frames (<= 60 px), actions detected", agree);
  o.give_actions = true;
  print_errors("Scene13 agreeing frames, actions from actions.txt", evaluate_i3db_poses(s, fl, o));
  // The GT json's own `ground` (a level camera 0.727 m above the floor) for comparison.
  I3dbFloor level;
  level.floor_z = -s.ground_y;
  o.give_actions = false;
  print_errors("Scene13 agreeing frames, GT json ground (level camera)", evaluate_i3db_poses(s, level, o));
  EXPECT_EQ(all.frames, 540);
  EXPECT_GT(agree.frames, 480);
  EXPECT_LT(agree.mpjpe_m, 0.45);
  EXPECT_LT(agree.root_relative_m, 0.20);
  EXPECT_LT(agree.fit_residual_px, 20.0);
}

TEST(I3db, PoseErrorFromLcrNet2dScene04AgreeingFrames) {
  HOLISTIC_REQUIRE_SHARED();
  const I3dbSequence s = load_i3db(i3db("Scene04"));
  const I3dbFloor fl = estimate_i3db_floor(s);
  std::printf("[i3db] Scene04 floor from GT ankles: camera %.3f m above the floor, pitch %.2f deg, "
              "roll %.2f deg (%d points); GT json ground y %.3f\n",
              -fl.floor_z, fl.pitch_rad * 180 / M_PI, fl.roll_rad * 180 / M_PI, fl.points, s.ground_y);
  I3dbPoseOptions o;
  o.max_disagreement_px = 60;
  const I3dbPoseErrors e = evaluate_i3db_poses(s, fl, o);
  print_errors("Scene04 agreeing frames (<= 60 px), actions detected", e);
  EXPECT_GT(e.frames, 50);
  EXPECT_LT(e.root_relative_m, 0.30);
}

TEST(I3db, ActionAccuracyOnLabelledFrames) {
  HOLISTIC_REQUIRE_SHARED();
  const ActionDetector& d = ActionDetector::builtin();
  ASSERT_TRUE(d.ready());
  for (const char* scene : {"Scene13", "Scene04"}) {
    const I3dbSequence s = load_i3db(i3db(scene));
    for (double agree : {std::numeric_limits<double>::infinity(), 60.0}) {
      const I3dbActionAccuracy a = evaluate_i3db_actions(s, d, agree);
      std::printf("[i3db] %s actions, %s frames: %.3f (%d/%d): sit %d/%d, stand %d/%d, walk %d/%d\n", scene,
                  std::isinf(agree) ? "all labelled" : "agreeing", a.accuracy(), a.total_correct, a.total,
                  a.correct[0], a.frames[0], a.correct[1], a.frames[1], a.correct[2], a.frames[2]);
      if (std::string(scene) == "Scene13" && std::isinf(agree)) {
        // Sitting is told apart from the rest; walking from standing barely is (see
        // docs/human-init.md): the overall figure stays above the 0.2 of guessing among
        // the five postures.
        EXPECT_GT(static_cast<double>(a.correct[0]) / a.frames[0], 0.5);
        EXPECT_GT(a.accuracy(), 0.3);
      }
    }
  }
}


TEST(I3db, FurnitureBoxesOnTheAnkleFloor) {
  HOLISTIC_REQUIRE_SHARED();
  for (const char* scene : {"Scene13", "Scene04"}) {
    const I3dbSequence s = load_i3db(i3db(scene));
    const I3dbFloor fl = estimate_i3db_floor(s);
    const std::vector<I3dbObject> objects = i3db_objects(load_i3db_parts(i3db(scene)), fl);
    std::printf("[i3db] %s: camera %.3f m above the ankle floor, pitch %.2f roll %.2f deg; %zu objects\n", scene,
                -fl.floor_z, fl.pitch_rad * 180 / M_PI, fl.roll_rad * 180 / M_PI, objects.size());
    for (const I3dbObject& o : objects)
      std::printf("[i3db]   %-10s %-6s size %.2f x %.2f x %.2f yaw %+.2f centre (%.2f, %.2f) parts' bottom %+.2f m\n",
                  o.group.c_str(), o.label.c_str(), o.box_in_world.size.x(), o.box_in_world.size.y(),
                  o.box_in_world.size.z(), o.box_in_world.yaw, o.box_in_world.center.x(), o.box_in_world.center.y(),
                  o.parts_bottom_above_floor_m);
    {
      std::vector<double> stature, hip_ankle;
      for (const I3dbFrame& f : s.frames) {
        if (!f.has_gt || f.label != "walking" || !(f.gt_2d_median_px <= 60)) continue;
        const Joints3& j = f.gt_cam;
        stature.push_back((j[kHeadTop] - 0.5 * (j[kLeftAnkle] + j[kRightAnkle])).norm());
        hip_ankle.push_back(((j[kLeftHip] - j[kLeftKnee]).norm() + (j[kLeftKnee] - j[kLeftAnkle]).norm()));
      }
      std::sort(stature.begin(), stature.end());
      std::sort(hip_ankle.begin(), hip_ankle.end());
      if (!stature.empty())
        std::printf("[i3db]   walking frames: head-ankle median %.3f m, leg length median %.3f m (n=%zu)\n",
                    stature[stature.size() / 2], hip_ankle[hip_ankle.size() / 2], stature.size());
    }
    const std::vector<int> frames = i3db_frame_choice(s, {});
    const Scene t = i3db_truth_scene(s, fl, objects, s.frames[frames[0]]);
    std::printf("[i3db]   %zu frames chosen; frame %d: %zu objects in view\n", frames.size(), s.frames[frames[0]].frame,
                t.objects.size());
  }
}

}  // namespace
}  // namespace holistic

