// Human half of `holistic init`: the Levenberg-Marquardt solver against known minima,
// the pose library's kinematics, the skeleton model, the paper's pinhole placement
// against hand computation, and the lift's accuracy on synthetic views (figures printed).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "init/action_detector.h"
#include "init/human_init.h"
#include "init/lift.h"
#include "init/lift_solver.h"
#include "init/lift_views.h"
#include "init/pose_library.h"
#include "synth/builder.h"

namespace holistic {
namespace {

// ---- Solver --------------------------------------------------------------------------


// The energy's stature reference is the standing template's size (scene/skeleton.h).
TEST(PoseLibrary, StandingTemplateIsTheStatureReference) {
  EXPECT_NEAR(leg_and_trunk_length_m(pose_template(false, kStand)), kReferenceLegAndTrunkM, 1e-5);
}

TEST(LiftSolver, RosenbrockReachesItsMinimum) {
  // r = (10 (y - x^2), 1 - x): the minimum 0 is at (1, 1), down a curved valley.
  const ResidualFunction f = [](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    r->resize(2);
    (*r)[0] = 10.0 * (x[1] - x[0] * x[0]);
    (*r)[1] = 1.0 - x[0];
  };
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  LmOptions o;
  o.max_iterations = 200;
  const LmResult res = minimize_lm(f, x0, o);
  EXPECT_NEAR(res.x[0], 1.0, 1e-6);
  EXPECT_NEAR(res.x[1], 1.0, 1e-6);
  EXPECT_LT(res.cost, 1e-12);
  // r(-1.2, 1) = (-4.4, 2.2): cost 0.5 * (19.36 + 4.84).
  EXPECT_NEAR(res.initial_cost, 12.1, 1e-9);
}

TEST(LiftSolver, RecoversCurveParameters) {
  // y = a exp(b t) + c sampled without noise: LM recovers (a, b, c) = (2, -0.7, 0.5).
  const ResidualFunction f = [](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    r->resize(20);
    for (int i = 0; i < 20; ++i) {
      const double t = 0.25 * i;
      (*r)[i] = x[0] * std::exp(x[1] * t) + x[2] - (2.0 * std::exp(-0.7 * t) + 0.5);
    }
  };
  const LmResult res = minimize_lm(f, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(res.x[0], 2.0, 1e-6);
  EXPECT_NEAR(res.x[1], -0.7, 1e-6);
  EXPECT_NEAR(res.x[2], 0.5, 1e-6);
  EXPECT_TRUE(res.converged);
}

TEST(LiftSolver, NumericJacobianMatchesHandDerivative) {
  // r(x) = (x0^2 x1, sin x1): J = [[2 x0 x1, x0^2], [0, cos x1]].
  const ResidualFunction f = [](const Eigen::VectorXd& x, Eigen::VectorXd* r) {
    r->resize(2);
    (*r)[0] = x[0] * x[0] * x[1];
    (*r)[1] = std::sin(x[1]);
  };
  const Eigen::MatrixXd J = numeric_jacobian(f, Eigen::Vector2d(1.5, 0.3));
  EXPECT_NEAR(J(0, 0), 0.9, 1e-7);
  EXPECT_NEAR(J(0, 1), 2.25, 1e-7);
  EXPECT_NEAR(J(1, 0), 0.0, 1e-9);
  EXPECT_NEAR(J(1, 1), std::cos(0.3), 1e-7);
}

// ---- Pose library and skeleton model -------------------------------------------------

double bone(const Joints3& j, int k) { return (j[k] - j[kJointParent[k]]).norm(); }

TEST(PoseLibrary, StandAndSitAreTheOriginalTemplates) {
  for (Action hands : {kRead, kCall, kHold, kUseLaptop, kNumActions}) {
    const Joints3 a = posture_template(Posture::kStand, hands), b = pose_template(false, hands);
    const Joints3 c = posture_template(Posture::kSit, hands), d = pose_template(true, hands);
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_EQ(a[j], b[j]);
      EXPECT_EQ(c[j], d[j]);
    }
  }
}

TEST(PoseLibrary, RotateSubtreeByHand) {
  // Turning the right leg forward by 90 degrees about +y at the right hip (0, -0.1, 0):
  // the knee (0.02, -0.1, -0.43) goes to (0.43, -0.1, 0.02) (Ry(-90) maps (x, z) to
  // (-z, x)), and nothing outside the leg moves.
  Joints3 j = pose_template(false, kNumActions);
  const Joints3 before = j;
  rotate_subtree(&j, kRightKnee, rot_y(-M_PI / 2));
  EXPECT_NEAR((j[kRightKnee] - Vec3(0.43, -0.1, 0.02)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((j[kRightAnkle] - Vec3(0.87, -0.1, 0.0)).norm(), 0.0, 1e-12);
  for (int k : {kPelvis, kRightHip, kLeftKnee, kHeadTop, kLeftWrist}) EXPECT_EQ(j[k], before[k]);
  EXPECT_TRUE(in_subtree(kRightWrist, kThorax));
  EXPECT_FALSE(in_subtree(kRightWrist, kLeftShoulder));
}

TEST(PoseLibrary, RandomPosesKeepTheTemplatesBones) {
  Rng rng(7);
  for (int p = 0; p < kNumPostures; ++p) {
    for (int rep = 0; rep < 20; ++rep) {
      const Posture posture = static_cast<Posture>(p);
      const Joints3 t = posture_template(posture, kHold), r = random_pose(posture, kHold, 1.0, rng);
      EXPECT_EQ(r[kPelvis], Vec3::Zero());
      for (int k = 1; k < kNumJoints; ++k) EXPECT_NEAR(bone(r, k), bone(t, k), 1e-9) << posture_name(posture);
    }
  }
  // Standing postures keep the head up, lying ones do not.
  EXPECT_GT(posture_template(Posture::kWalk, kNumActions)[kHeadTop].z(), 0.7);
  EXPECT_GT(posture_template(Posture::kBend, kNumActions)[kHeadTop].x(), 0.5);
  EXPECT_LT(std::abs(posture_template(Posture::kLie, kNumActions)[kHeadTop].z()), 0.1);
}

TEST(SkeletonModel, ZeroParametersGiveTheTemplate) {
  const Joints3 t = posture_template(Posture::kWalk, kCall);
  const SkeletonModel m(t);
  const Eigen::VectorXd x = m.initial(Vec3(1, 2, -0.4), M_PI / 2);
  const Joints3 local = m.local_joints(x), world = m.world_joints(x);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR((local[j] - t[j]).norm(), 0.0, 1e-12);
    // yaw 90 degrees: person +x is world +y.
    EXPECT_NEAR((world[j] - (Vec3(1, 2, -0.4) + Vec3(-t[j].y(), t[j].x(), t[j].z()))).norm(), 0.0, 1e-12);
  }
  // Any parameters keep the bone lengths; a rotation of pi/2 in a tangent direction turns
  // the bone by a right angle.
  Eigen::VectorXd y = x;
  y[4 + 2 * (kRightKnee - 1)] = M_PI / 2;
  const Joints3 bent = m.local_joints(y);
  const Vec3 before = t[kRightKnee] - t[kRightHip], after = bent[kRightKnee] - bent[kRightHip];
  EXPECT_NEAR(before.norm(), after.norm(), 1e-12);
  EXPECT_NEAR(before.dot(after), 0.0, 1e-9);
}

TEST(LiftProblem, AnalyticJacobianMatchesNumeric) {
  // A bent pose seen by a pitched camera: every column of the chain rule (pelvis, yaw,
  // bone tangents through the exp map) against central differences.
  const Joints3 t = posture_template(Posture::kWalk, kHold);
  const SkeletonModel m(t);
  Camera cam;
  cam.K << 900, 0, 640, 0, 880, 360, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(-0.3, 0.05);
  Keypoints2 kp;
  Rng rng(5);
  for (int j = 0; j < kNumJoints; ++j) {
    kp.uv[j] = Vec2(rng.uniform(400, 900), rng.uniform(100, 700));
    kp.confidence[j] = j == kNeck ? 0.0 : rng.uniform(0.3, 1.0);
  }
  const LiftProblem prob(m, kp, cam, LiftOptions{});
  EXPECT_EQ(prob.observed(), 16);
  Eigen::VectorXd x = m.initial(Vec3(0.3, 4.0, -0.5), 0.7);
  for (int i = 4; i < x.size(); ++i) x[i] = 0.4 * rng.normal();
  x[4 + 2 * (kLeftElbow - 1)] = 0.0;  // the exp map's small-angle branch
  x[4 + 2 * (kLeftElbow - 1) + 1] = 0.0;
  Eigen::MatrixXd analytic;
  prob.jacobian(x, &analytic);
  const Eigen::MatrixXd numeric =
      numeric_jacobian([&](const Eigen::VectorXd& y, Eigen::VectorXd* r) { prob.residuals(y, r); }, x);
  ASSERT_EQ(analytic.rows(), numeric.rows());
  EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-5 * (1 + numeric.cwiseAbs().maxCoeff()));
  // The rigid starts' four columns are the full Jacobian's, to the bit.
  Eigen::MatrixXd root;
  prob.jacobian(x, &root, /*root_only=*/true);
  ASSERT_EQ(root.cols(), 4);
  EXPECT_TRUE((root.array() == analytic.leftCols<4>().array()).all());
}

// The lift's normal matrix from the Jacobian's nonzeros: every nonzero of jacobian() is
// in the pattern, the pattern and the search for nonzeros give the same bits, and both
// equal the dense J^T J. One joint is put behind the camera, so its rows are zero.
TEST(LiftProblem, NormalMatrixFromThePatternIsTheDenseProduct) {
  const SkeletonModel m(posture_template(Posture::kSit, kNumActions));
  Camera cam;
  cam.K << 700, 0, 320, 0, 690, 240, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(-0.2, 0.03);
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Keypoints2 kp;
    for (int j = 0; j < kNumJoints; ++j) {
      kp.uv[j] = Vec2(rng.uniform(100, 500), rng.uniform(50, 450));
      kp.confidence[j] = rng.uniform() < 0.2 ? 0.0 : rng.uniform(0.3, 1.0);
    }
    const LiftProblem prob(m, kp, cam, LiftOptions{});
    Eigen::VectorXd x = m.initial(Vec3(rng.uniform(-1, 1), rng.uniform(1.0, 6.0), -1.0), rng.uniform(-3, 3));
    for (int i = 4; i < x.size(); ++i) x[i] = 0.5 * rng.normal();
    if (trial % 4 == 0) x[1] = 0.05;  // the pelvis at the camera: some joints behind it
    Eigen::MatrixXd J;
    prob.jacobian(x, &J);
    const JacobianPattern& p = prob.pattern();
    ASSERT_EQ(static_cast<int>(p.row_start.size()), J.rows() + 1);
    Eigen::MatrixXd outside = J;
    for (int i = 0; i < J.rows(); ++i)
      for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) outside(i, p.cols[k]) = 0.0;
    EXPECT_EQ(outside.cwiseAbs().maxCoeff(), 0.0) << "a nonzero outside the pattern, trial " << trial;
    Eigen::MatrixXd with_pattern, searched;
    normal_matrix(J, &p, &with_pattern);
    normal_matrix(J, nullptr, &searched);
    EXPECT_TRUE((with_pattern.array() == searched.array()).all()) << "trial " << trial;
    // A pattern of another shape is not used: the result is the searched one.
    JacobianPattern wrong;
    wrong.cols = {0};
    wrong.row_start = {0, 1};
    Eigen::MatrixXd with_wrong;
    normal_matrix(J, &wrong, &with_wrong);
    EXPECT_TRUE((with_wrong.array() == searched.array()).all()) << "trial " << trial;
    const Eigen::MatrixXd dense = J.transpose() * J;
    EXPECT_LE((with_pattern - dense).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + dense.cwiseAbs().maxCoeff()));
    EXPECT_TRUE(with_pattern.isApprox(with_pattern.transpose(), 0.0));
  }
}

TEST(Lift, PostureProbabilitiesByHand) {
  // sit 0.9 and sit_at 0.95 -> sit 0.95; stand 0.1; others 0; floor 0.05 each:
  // (1.0, 0.05, 0.15, 0.05, 0.05) / 1.3 in stand, walk, sit, bend, lie order... stand 0.15.
  const auto p = posture_probabilities({{"sit", 0.9}, {"sit_at", 0.95}, {"stand", 0.1}});
  EXPECT_NEAR(p[0], 0.15 / 1.3, 1e-12);
  EXPECT_NEAR(p[1], 0.05 / 1.3, 1e-12);
  EXPECT_NEAR(p[2], 1.00 / 1.3, 1e-12);
  EXPECT_NEAR(p[4], 0.05 / 1.3, 1e-12);
  const auto u = posture_probabilities({});
  for (double v : u) EXPECT_DOUBLE_EQ(v, 0.2);
  EXPECT_EQ(hand_action({{"read", 0.4}, {"call", 0.7}, {"hold", 0.6}}), kCall);
  EXPECT_EQ(hand_action({{"read", 0.4}}), kNumActions);
}

// ---- Placement ------------------------------------------------------------------------

Scene one_person(const Joints3& local, const Vec3& pelvis, double yaw, const Camera& cam) {
  Scene s;
  s.camera = cam;
  s.image = ImageInfo{"", 1280, 720};
  SceneHuman h;
  h.id = "h1";
  HumanPose p;
  p.joint_local = local;
  p.pelvis_in_world = pelvis;
  p.yaw = yaw;
  h.pose = p;
  h.actions = {{"stand", 1.0}};
  s.humans.push_back(h);
  project_observations(&s);
  s.humans[0].pose.reset();
  return s;
}

Camera test_camera(double pitch) {
  Camera c;
  c.K << 1000, 0, 640, 0, 1000, 360, 0, 0, 1;
  c.cam_from_world = cam_from_world_from_pitch_roll(pitch, 0.0);
  return c;
}

TEST(HumanInit, PinholeAnchorByHand) {
  // Level camera 1.5 m above the floor; a template stander 4 m ahead. The lower ankle's
  // pixel v = 360 + 1000 * (1.5 - 0.08) / 4 = 715 (u = 640 - 1000 * 0.1 / 4 for the right
  // ankle when facing the camera), so alpha [v; 1] = K R v3D with v3D.z = -1.42 gives
  // v3D = (-0.1, 4.0, -1.42): the pose lands with its pelvis at (0, 4, -0.55).
  const Joints3 t = pose_template(false, kNumActions);
  Scene s = one_person(t, Vec3(0, 4, -1.5 + kStandingPelvisHeightM), -M_PI / 2, test_camera(0.0));
  EXPECT_NEAR(s.humans[0].keypoints.uv[kRightAnkle].y(), 715.0, 1e-9);
  HumanInitOptions o;
  o.detect_actions = false;
  o.stature_ratio = 1.0;  // the person is the template itself
  const HumanInitReport rep = init_humans(&s, -1.5, o);
  ASSERT_EQ(rep.posed, 1);
  const HumanInitPerson& p = rep.people[0];
  EXPECT_TRUE(p.anchor_joint == kRightAnkle || p.anchor_joint == kLeftAnkle);
  EXPECT_DOUBLE_EQ(p.anchor_height_m, 0.08);
  EXPECT_EQ(p.posture, "stand");
  const HumanPose& pose = *s.humans[0].pose;
  EXPECT_NEAR((pose.joint_in_world(p.anchor_joint).z()), -1.42, 1e-9);
  EXPECT_NEAR((pose.pelvis_in_world - Vec3(0, 4, -0.55)).norm(), 0.0, 0.02);
  EXPECT_NEAR(pose.scale, 1.0, 0.02);
  EXPECT_LT(p.fit_residual_px, 1.0);
  EXPECT_FALSE(p.actions_detected);
  EXPECT_EQ(s.humans[0].actions.at("stand"), 1.0);  // kept
}

// Init detects the actions ahead of the camera (which reads the postures they imply);
// what it detects there is what init_humans would have, and the report still says so.
TEST(HumanInit, ActionsDetectedAheadAreTheOnesInitWouldDetect) {
  if (!ActionDetector::builtin().ready()) GTEST_SKIP() << "the action detector has no weights";
  Scene a = one_person(pose_template(false, kNumActions), Vec3(0, 4, -1.5 + kStandingPelvisHeightM), -M_PI / 2,
                       test_camera(-0.1));
  a.humans[0].actions.clear();
  SceneHuman given = a.humans[0], sparse = a.humans[0];
  given.id = "given";
  given.actions = {{"sit", 1.0}};
  sparse.id = "sparse";
  for (int j = 3; j < kNumJoints; ++j) sparse.keypoints.confidence[j] = 0;
  a.humans.push_back(given);
  a.humans.push_back(sparse);
  Scene b = a;
  const HumanInitOptions o;
  const std::vector<bool> detected = detect_missing_actions(&b, o);
  ASSERT_EQ(detected, (std::vector<bool>{true, false, false}));
  EXPECT_FALSE(b.humans[0].actions.empty());
  EXPECT_EQ(b.humans[1].actions, given.actions);  // given: kept
  EXPECT_TRUE(b.humans[2].actions.empty());       // too few keypoints to lift: left alone
  const HumanInitReport ra = init_humans(&a, -1.5, o), rb = init_humans(&b, -1.5, o, &detected);
  EXPECT_EQ(a.humans[0].actions, b.humans[0].actions);
  ASSERT_TRUE(a.humans[0].pose && b.humans[0].pose);
  EXPECT_EQ(a.humans[0].pose->pelvis_in_world, b.humans[0].pose->pelvis_in_world);
  ASSERT_EQ(ra.people.size(), 3u);
  ASSERT_EQ(rb.people.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(ra.people[k].actions_detected, rb.people[k].actions_detected) << k;
  EXPECT_TRUE(rb.people[0].actions_detected);
  EXPECT_FALSE(rb.people[1].actions_detected);
}

TEST(HumanInit, OptionsValidate) {
  HumanInitOptions o;
  std::string e;
  EXPECT_TRUE(o.validate(&e));
  o.min_scale = 1.5;
  EXPECT_FALSE(o.validate(&e));
  EXPECT_NE(e.find("scale"), std::string::npos);
  o = {};
  o.min_joints = 1;
  EXPECT_FALSE(o.validate(&e));
  o = {};
  o.max_lowest_joint_m = 0;
  EXPECT_FALSE(o.validate(&e));
  EXPECT_NE(e.find("max_lowest_joint_m"), std::string::npos);
  o = {};
  o.min_joint_range_m = -1;
  EXPECT_FALSE(o.validate(&e));
}

TEST(HumanInit, TooFewKeypointsLeavesThePersonAlone) {
  Scene s = one_person(pose_template(false, kNumActions), Vec3(0, 4, -0.55), 0.0, test_camera(-0.2));
  for (int j = 3; j < kNumJoints; ++j) s.humans[0].keypoints.confidence[j] = 0;
  const HumanInitReport rep = init_humans(&s, -1.5, {});
  EXPECT_EQ(rep.posed, 0);
  EXPECT_FALSE(s.humans[0].pose.has_value());
  EXPECT_EQ(rep.warnings.size() >= 1, true);
}

// ---- Lift accuracy on synthetic views --------------------------------------------------

struct LiftStats {
  double local_m = 0, world_m = 0, pelvis_m = 0;
  int n = 0, posture_right = 0;
  std::array<double, 3> world_by_posture{}, local_by_posture{};
  std::array<int, 3> n_by_posture{};
  void print(const char* what) const {
    std::printf("[lift] %s: local %.3f m, world %.3f m, pelvis %.3f m, posture right %d/%d\n", what,
                local_m, world_m, pelvis_m, posture_right, n);
    for (int p = 0; p < 3; ++p)
      std::printf("[lift]   %-5s local %.3f m, world %.3f m (n=%d)\n",
                  std::string(posture_name(static_cast<Posture>(p))).c_str(),
                  local_by_posture[p] / n_by_posture[p], world_by_posture[p] / n_by_posture[p], n_by_posture[p]);
  }
};

// Mean joint distances over `n` random library poses seen from random cameras:
// local = pelvis-aligned (world axes, so yaw errors count), world = absolute.
LiftStats measure(int n, std::uint64_t seed, const ViewOptions& vo, bool with_actions) {
  Rng rng(seed);
  LiftStats st;
  HumanInitOptions o;
  o.detect_actions = !with_actions;
  for (int i = 0; i < n; ++i) {
    const Posture posture = static_cast<Posture>(i % 3 == 2 ? 2 : i % 3);  // stand, walk, sit
    const Joints3 local = random_pose(posture, kNumActions, 1.0, rng);
    const PersonView v = random_person_view(local, library_pelvis_height(posture, local, rng), rng, vo);
    Scene s;
    s.camera = v.camera;
    SceneHuman h;
    h.id = "h";
    h.keypoints = v.keypoints;
    if (with_actions) h.actions = {{std::string(action_name(posture_action(posture))), 0.9}};
    s.humans.push_back(h);
    const HumanInitReport rep = init_humans(&s, v.floor_z, o);
    if (!rep.posed) continue;
    const Joints3 a = s.humans[0].pose->joints_in_world(), b = v.truth.joints_in_world();
    double l = 0, w = 0;
    for (int j = 0; j < kNumJoints; ++j) {
      l += ((a[j] - a[0]) - (b[j] - b[0])).norm();
      w += (a[j] - b[j]).norm();
    }
    st.local_m += l / kNumJoints;
    st.world_m += w / kNumJoints;
    st.pelvis_m += (a[0] - b[0]).norm();
    st.posture_right += rep.people[0].posture == posture_name(posture);
    st.local_by_posture[static_cast<int>(posture)] += l / kNumJoints;
    st.world_by_posture[static_cast<int>(posture)] += w / kNumJoints;
    ++st.n_by_posture[static_cast<int>(posture)];
    ++st.n;
  }
  st.local_m /= st.n;
  st.world_m /= st.n;
  st.pelvis_m /= st.n;
  return st;
}

TEST(Lift, RecoversSyntheticPosesFromCleanKeypoints) {
  ViewOptions vo;
  vo.keypoint_noise_rel = 0;
  vo.drop_probability = 0;
  vo.coco_probability = 0;
  vo.legs_hidden_probability = 0;
  const LiftStats st = measure(60, 11, vo, true);
  st.print("clean keypoints, actions given");
  EXPECT_EQ(st.n, 60);
  EXPECT_LT(st.local_m, 0.10);
  EXPECT_LT(st.world_m, 0.20);
}

TEST(Lift, RecoversSyntheticPosesFromNoisyKeypoints) {
  const LiftStats st = measure(60, 12, ViewOptions{}, false);
  st.print("noisy keypoints (1.5% noise, drops, COCO layouts), actions detected");
  EXPECT_GT(st.n, 55);
  EXPECT_LT(st.local_m, 0.15);
  EXPECT_LT(st.world_m, 0.30);
}

TEST(HumanInit, Deterministic) {
  Scene a = make_office_scene({.with_standing_person = true});
  for (SceneHuman& h : a.humans) h.pose.reset();
  Scene b = a;
  const HumanInitReport ra = init_humans(&a, -1.4, {}), rb = init_humans(&b, -1.4, {});
  ASSERT_EQ(ra.posed, 2);
  for (size_t i = 0; i < a.humans.size(); ++i) {
    const Joints3 ja = a.humans[i].pose->joints_in_world(), jb = b.humans[i].pose->joints_in_world();
    for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(ja[j], jb[j]);
  }
}

TEST(HumanInit, OfficeScenePeople) {
  const Scene truth = make_office_scene({.with_standing_person = true});
  Scene s = truth;
  for (SceneHuman& h : s.humans) h.pose.reset();
  const HumanInitReport rep = init_humans(&s, -1.4, {});
  ASSERT_EQ(rep.posed, 2);
  for (size_t i = 0; i < s.humans.size(); ++i) {
    const Joints3 a = s.humans[i].pose->joints_in_world(), b = truth.humans[i].pose->joints_in_world();
    double e = 0;
    for (int j = 0; j < kNumJoints; ++j) e += (a[j] - b[j]).norm() / kNumJoints;
    const HumanInitPerson& p = rep.people[i];
    std::printf("[office] %s: posture %s anchor %s h0 %.2f scale %.3f residual %.1f px, "
                "world error %.3f m\n",
                p.id.c_str(), p.posture.c_str(), std::string(joint_name(p.anchor_joint)).c_str(),
                p.anchor_height_m, p.scale, p.fit_residual_px, e);
    EXPECT_LT(e, 0.15);
  }
  EXPECT_EQ(rep.people[0].posture, "sit");
  EXPECT_EQ(rep.people[1].posture, "stand");
}

TEST(HumanInit, SpeedPerPerson) {
  // Informational: the lift tries 5 postures x 8 rigid starts and 2 full fits each.
  Scene base = make_office_scene({.with_standing_person = true});
  for (SceneHuman& h : base.humans) h.pose.reset();
  constexpr int kRuns = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kRuns; ++r) {
    Scene s = base;
    init_humans(&s, -1.4, {});
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
                    (kRuns * base.humans.size());
  std::printf("[speed] init_humans: %.2f ms per person (office scene, actions detected)\n", ms);
  EXPECT_LT(ms, 100.0);
}

}  // namespace
}  // namespace holistic
