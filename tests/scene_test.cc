// Tests of the scene layer: skeleton, keypoint layouts, the category table and the
// scene document reader / writer (docs/scene-format.md), including every bad-input case.
#include "scene/scene.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include "scene/categories.h"
#include "scene/io.h"
#include "scene/keypoints.h"
#include "scene/skeleton.h"
#include "shared_data.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Ptr = json::json_pointer;

// ---------------------------------------------------------------- skeleton

// A standing person in their own frame: +x forward, +y left, +z up, pelvis at 0.
// clang-format off
Joints3 standing_local() {
  Joints3 j;
  j[kPelvis] = {0, 0, 0};
  j[kRightHip] = {0, -0.12, 0};      j[kLeftHip] = {0, 0.12, 0};
  j[kRightKnee] = {0.02, -0.12, -0.45}; j[kLeftKnee] = {0.02, 0.12, -0.45};
  j[kRightAnkle] = {0, -0.12, -0.88};   j[kLeftAnkle] = {0, 0.12, -0.88};
  j[kSpine] = {0, 0, 0.25};   j[kThorax] = {0, 0, 0.5};
  j[kNeck] = {0.02, 0, 0.6};  j[kHeadTop] = {0, 0, 0.8};
  j[kLeftShoulder] = {0, 0.18, 0.48};  j[kRightShoulder] = {0, -0.18, 0.48};
  j[kLeftElbow] = {0.05, 0.22, 0.2};   j[kRightElbow] = {0.05, -0.22, 0.2};
  j[kLeftWrist] = {0.2, 0.2, 0.05};    j[kRightWrist] = {0.2, -0.2, 0.05};
  return j;
}
// clang-format on

TEST(Skeleton, TreeIsRootedAtPelvis) {
  EXPECT_EQ(kJointParent[kPelvis], -1);
  for (int j = 1; j < kNumJoints; ++j) {
    int k = j, steps = 0;
    while (k != kPelvis && steps++ < kNumJoints) k = kJointParent[k];
    EXPECT_EQ(k, kPelvis) << joint_name(j);
  }
  EXPECT_EQ(kJointParent[kLeftWrist], kLeftElbow);
  EXPECT_EQ(kJointParent[kRightShoulder], kThorax);
  EXPECT_EQ(kJointParent[kHeadTop], kNeck);
  EXPECT_EQ(kJointParent[kLeftHip], kPelvis);
  EXPECT_EQ(joint_name(kHeadTop), "head_top");
  EXPECT_EQ(joint_name(kRightWrist), "right_wrist");
}

TEST(Skeleton, FromJointsRoundTrip) {
  for (double yaw : {0.0, 1.2, -2.5, 3.1}) {
    HumanPose p;
    p.pelvis_in_world = Vec3(0.4, 3.0, -0.6);
    p.yaw = yaw;
    p.joint_local = standing_local();
    const Joints3 world = p.joints_in_world();
    const HumanPose q = HumanPose::from_joints(world);
    EXPECT_NEAR(q.yaw, yaw, 1e-12);
    EXPECT_DOUBLE_EQ(q.scale, 1.0);
    const Joints3 again = q.joints_in_world();
    for (int j = 0; j < kNumJoints; ++j) EXPECT_LT((again[j] - world[j]).norm(), 1e-12);
  }
}

TEST(Skeleton, YawFollowsHipsAndShoulders) {
  HumanPose p;
  p.joint_local = standing_local();
  p.yaw = std::numbers::pi / 2;  // facing world +y: the person's left is world -x
  const HumanPose q = HumanPose::from_joints(p.joints_in_world());
  EXPECT_NEAR(q.yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_LT((q.forward() - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((q.joint_in_world(kLeftHip) - Vec3(-0.12, 0, 0)).norm(), 1e-12);
  p.yaw = std::numbers::pi;  // stays in (-pi, pi]
  EXPECT_NEAR(HumanPose::from_joints(p.joints_in_world()).yaw, std::numbers::pi, 1e-9);
}

// ---------------------------------------------------------------- keypoints

std::vector<Vec3> numbered_points(int n) {
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(10.0 * i, 100.0 + i, 0.5 + 0.01 * i);
  return pts;
}

TEST(Keypoints, LayoutNamesAndCounts) {
  const std::pair<const char*, int> layouts[] = {
      {"h36m17", 17}, {"coco17", 17}, {"openpose18", 18}, {"body25", 25}, {"mpii16", 16}};
  for (const auto& [name, count] : layouts) {
    const auto l = parse_keypoint_layout(name);
    ASSERT_TRUE(l) << name;
    EXPECT_EQ(keypoint_layout_name(*l), name);
    EXPECT_EQ(keypoint_count(*l), count);
  }
  EXPECT_FALSE(parse_keypoint_layout("coco18"));
}

TEST(Keypoints, Coco17ByHand) {
  auto pts = numbered_points(17);
  const Keypoints2 k = map_keypoints(KeypointLayout::kCoco17, pts);
  // Direct joints: COCO 12 is the right hip, 9 the left wrist.
  EXPECT_EQ(k.uv[kRightHip], Vec2(120, 112));
  EXPECT_DOUBLE_EQ(k.confidence[kRightHip], pts[12].z());
  EXPECT_EQ(k.uv[kLeftWrist], Vec2(90, 109));
  EXPECT_EQ(k.uv[kRightAnkle], Vec2(160, 116));
  // Pelvis = mid hips (11, 12) with the lower score; thorax = mid shoulders (5, 6).
  EXPECT_EQ(k.uv[kPelvis], Vec2(115, 111.5));
  EXPECT_DOUBLE_EQ(k.confidence[kPelvis], pts[11].z());
  EXPECT_EQ(k.uv[kThorax], Vec2(55, 105.5));
  EXPECT_EQ(k.uv[kSpine], Vec2(85, 108.5));
  EXPECT_DOUBLE_EQ(k.confidence[kSpine], pts[5].z());
  EXPECT_EQ(k.confidence[kNeck], 0.0);     // COCO has no neck
  EXPECT_EQ(k.confidence[kHeadTop], 0.0);  // nor a head top
  // A missing hip makes pelvis and spine missing, not a point at the other hip.
  pts[11].z() = 0.0;
  const Keypoints2 m = map_keypoints(KeypointLayout::kCoco17, pts);
  EXPECT_EQ(m.confidence[kPelvis], 0.0);
  EXPECT_EQ(m.confidence[kSpine], 0.0);
  EXPECT_GT(m.confidence[kThorax], 0.0);
}

TEST(Keypoints, OtherLayouts) {
  const auto h = map_keypoints(KeypointLayout::kH36m17, numbered_points(17));
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(h.uv[j], Vec2(10.0 * j, 100.0 + j));
  const auto op = map_keypoints(KeypointLayout::kOpenpose18, numbered_points(18));
  EXPECT_EQ(op.uv[kNeck], Vec2(10, 101));      // OpenPose 1 is the neck
  EXPECT_EQ(op.uv[kRightHip], Vec2(80, 108));  // 8 r_hip
  EXPECT_EQ(op.uv[kPelvis], Vec2(95, 109.5));  // mid of 8 and 11
  EXPECT_EQ(op.confidence[kHeadTop], 0.0);
  const auto b = map_keypoints(KeypointLayout::kBody25, numbered_points(25));
  EXPECT_EQ(b.uv[kPelvis], Vec2(80, 108));  // BODY_25 8 is the mid hip itself
  EXPECT_EQ(b.uv[kLeftAnkle], Vec2(140, 114));
  const auto mp = map_keypoints(KeypointLayout::kMpii16, numbered_points(16));
  EXPECT_EQ(mp.uv[kPelvis], Vec2(60, 106));
  EXPECT_EQ(mp.uv[kHeadTop], Vec2(90, 109));
  EXPECT_EQ(mp.uv[kRightAnkle], Vec2(0, 100));
  EXPECT_EQ(mp.uv[kLeftWrist], Vec2(150, 115));
  EXPECT_EQ(mp.uv[kSpine], Vec2(65, 106.5));  // between pelvis (6) and thorax (7)
  EXPECT_THROW(map_keypoints(KeypointLayout::kCoco17, numbered_points(18)), std::invalid_argument);
}

// ---------------------------------------------------------------- categories

TEST(Categories, TableCoversTheSpec) {
  const CategoryTable& t = CategoryTable::builtin();
  EXPECT_GE(t.size(), 35);
  for (const char* n :
       {"chair",     "sofa",         "stool",        "bench",       "bed",      "table",
        "desk",      "coffee_table", "dining_table", "night_stand", "dresser",  "cabinet",
        "bookshelf", "shelf",        "counter",      "sink",        "toilet",   "bathtub",
        "tv",        "monitor",      "computer",     "laptop",      "keyboard", "book",
        "paper",     "notebook",     "tablet",       "phone",       "cup",      "bottle",
        "lamp",      "pillow",       "box",          "bag",         "picture",  "door",
        "window"}) {
    const int i = t.find(n);
    ASSERT_NE(i, t.unknown_index()) << n;
    EXPECT_EQ(t[i].name, n);
  }
  for (int i = 0; i < t.size(); ++i) {
    EXPECT_GT(t[i].size_mean_m.minCoeff(), 0.0) << t[i].name;
    EXPECT_GT(t[i].size_std_m.minCoeff(), 0.0) << t[i].name;
    double sum = 0.0;
    for (const auto& [parent, p] : t[i].support_prior) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-12) << t[i].name;
  }
}

TEST(Categories, TheBuiltInTableIsTheShippedFile) {
  // The binary embeds data/categories.json as rows of plain data without its source
  // notes (cmake/embed/category_rows.cc): every field the code reads must survive, value
  // for value, and the rows take the checks and normalisation of from_json.
  std::ifstream in(std::string(HOLISTIC_SOURCE_DIR) + "/data/categories.json");
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const CategoryTable file = CategoryTable::from_json_text(text);
  const CategoryTable& t = CategoryTable::builtin();
  ASSERT_EQ(t.size(), file.size());
  EXPECT_EQ(t.unknown_index(), file.unknown_index());
  for (int i = 0; i < t.size(); ++i) {
    const Category &a = t[i], &b = file[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.size_mean_m, b.size_mean_m) << a.name;
    EXPECT_EQ(a.size_std_m, b.size_std_m) << a.name;
    EXPECT_EQ(a.container, b.container) << a.name;
    EXPECT_EQ(a.small, b.small) << a.name;
    EXPECT_EQ(a.support_prior, b.support_prior) << a.name;
    EXPECT_EQ(a.interactions, b.interactions) << a.name;
    EXPECT_EQ(a.aliases, b.aliases) << a.name;
    EXPECT_EQ(a.seat_height_fraction, b.seat_height_fraction) << a.name;
  }
}

TEST(Categories, Lookups) {
  const CategoryTable& t = CategoryTable::builtin();
  auto name = [&](const char* n) { return t[t.find(n)].name; };
  EXPECT_EQ(name("Night Stand"), "night_stand");
  EXPECT_EQ(name("nightstand"), "night_stand");
  EXPECT_EQ(name("night-stand"), "night_stand");
  EXPECT_EQ(name("endtable"), "night_stand");
  EXPECT_EQ(name("couch"), "sofa");
  EXPECT_EQ(name("dining table"), "dining_table");
  EXPECT_EQ(name("cell phone"), "phone");
  EXPECT_EQ(name("television"), "tv");
  EXPECT_EQ(name("books"), "book");
  EXPECT_EQ(name("shelves"), "shelf");
  EXPECT_EQ(name("sofa_chair"), "chair");
  EXPECT_EQ(name("refridgerator"), "refrigerator");
  EXPECT_EQ(name("CHAIR"), "chair");
  EXPECT_EQ(name("  Night Stand\t"), "night_stand");  // surrounding blanks do not count
  EXPECT_EQ(t.find("night  stand"), t.unknown_index());
  EXPECT_EQ(t.find("chai"), t.unknown_index());
  EXPECT_EQ(t.find(""), t.unknown_index());
  EXPECT_EQ(t.find("spaceship"), t.unknown_index());
  EXPECT_EQ(t[t.unknown_index()].name, "unknown");
  EXPECT_FALSE(t.known("spaceship"));
  EXPECT_TRUE(t.known("unknown"));
  EXPECT_TRUE(t.known("Coffee Table"));
}

TEST(Categories, FlagsAndInteractions) {
  const CategoryTable& t = CategoryTable::builtin();
  EXPECT_TRUE(t[t.find("phone")].small);
  EXPECT_FALSE(t[t.find("sofa")].small);
  EXPECT_TRUE(t[t.find("cabinet")].container);
  EXPECT_FALSE(t[t.find("chair")].container);
  EXPECT_TRUE(t.takes_part_in(t.find("chair"), "sit"));
  EXPECT_TRUE(t.takes_part_in(t.find("bed"), "sit"));
  EXPECT_TRUE(t.takes_part_in(t.find("desk"), "sit_at"));
  EXPECT_TRUE(t.takes_part_in(t.find("phone"), "call"));
  EXPECT_TRUE(t.takes_part_in(t.find("phone"), "read"));
  EXPECT_TRUE(t.takes_part_in(t.find("cup"), "hold"));
  EXPECT_TRUE(t.takes_part_in(t.find("laptop"), "use_laptop"));
  EXPECT_FALSE(t.takes_part_in(t.find("chair"), "read"));
  EXPECT_FALSE(t.takes_part_in(-1, "sit"));
}

TEST(Categories, SupportPrior) {
  const CategoryTable& t = CategoryTable::builtin();
  const int chair = t.find("chair");
  ASSERT_FALSE(t[chair].support_prior.empty());
  EXPECT_EQ(t[chair].support_prior.front().first, "floor");  // sorted, most probable first
  EXPECT_GT(t.support_probability(chair, "floor"), 0.9);
  EXPECT_EQ(t.support_probability(chair, "Floor"), t.support_probability(chair, "floor"));
  EXPECT_DOUBLE_EQ(t.support_probability(chair, "toilet"), 1e-3);  // unlisted
  const int cup = t.find("cup");
  EXPECT_GT(t.support_probability(cup, "desk"), t.support_probability(cup, "floor"));
  EXPECT_GT(t.support_probability(t.find("pillow"), "bed"), 0.5);
  EXPECT_GT(t.support_probability(t.find("window"), "wall"), 0.5);
}

TEST(Categories, MalformedTableNamesThePath) {
  try {
    CategoryTable::from_json_text(R"({"categories": [{"name": "chair",
        "size_mean_m": [0.5, 0.5], "size_std_m": [0.1, 0.1, 0.1]}]})");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/categories/0/size_mean_m"), std::string::npos);
  }
  EXPECT_THROW(CategoryTable::from_json_text(R"({"categories": [{"name": "chair",
      "size_mean_m": [0.5, 0.5, 1], "size_std_m": [0.1, 0.1, 0.1]}]})"),  // no "unknown"
               std::runtime_error);
  try {
    CategoryTable::from_json_text(R"({"categories": [{"name": "unknown",
        "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1], "interactions": ["sitt"]}]})");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/categories/0/interactions/0"), std::string::npos);
  }
  EXPECT_THROW(CategoryTable::from_json_text("{"), std::runtime_error);
}

TEST(Categories, ASpellingOfTwoCategoriesIsRefused) {
  const auto table = [](const char* second) {
    return std::string(R"({"categories": [{"name": "unknown", "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1]},
        {"name": "night_stand", "aliases": ["endtable"], "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1]},
        )") + second + "]}";
  };
  for (const char* clash : {R"({"name": "Night Stand", "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1]})",
                            R"({"name": "side", "aliases": [" EndTable"], "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1]})"}) {
    try {
      CategoryTable::from_json_text(table(clash));
      FAIL() << clash;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/categories/2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("already names category \"night_stand\""), std::string::npos) << e.what();
    }
  }
  // A category may repeat its own spelling; a new spelling is fine.
  const CategoryTable t = CategoryTable::from_json_text(
      table(R"({"name": "desk", "aliases": ["Desk", "writing desk"], "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1]})"));
  EXPECT_EQ(t[t.find("writing-desk")].name, "desk");
  EXPECT_EQ(t[t.find("ENDTABLE")].name, "night_stand");
}

TEST(Categories, SeatHeightFraction) {
  const CategoryTable& t = CategoryTable::builtin();
  // A chair's box holds its backrest: one sits well below its top.
  EXPECT_GT(t[t.find("chair")].seat_height_fraction, 0.3);
  EXPECT_LT(t[t.find("chair")].seat_height_fraction, 0.7);
  EXPECT_DOUBLE_EQ(t[t.find("cup")].seat_height_fraction, 1.0);  // the default
  const auto table = [](const std::string& fraction) {
    return R"({"categories": [{"name": "unknown", "size_mean_m": [1, 1, 1], "size_std_m": [1, 1, 1],
               "seat_height_fraction": )" + fraction + "}]}";
  };
  EXPECT_DOUBLE_EQ(CategoryTable::from_json_text(table("0.4"))[0].seat_height_fraction, 0.4);
  for (const char* bad : {"0", "1.5", "\"high\""}) {
    try {
      CategoryTable::from_json_text(table(bad));
      FAIL() << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/categories/0/seat_height_fraction"), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------- reader / writer

json mat_json(const Mat3& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

json box_json(Vec3 c, Vec3 s, double yaw) {
  return {{"center", {c.x(), c.y(), c.z()}}, {"size", {s.x(), s.y(), s.z()}}, {"yaw", yaw}};
}

// A document using every field of the spec, with unknown keys at several levels.
json complete_doc() {
  HumanPose pose;
  pose.pelvis_in_world = Vec3(0.3, 2.5, -0.55);
  pose.yaw = -1.9;
  pose.joint_local = standing_local();
  json joints = json::array();
  for (const Vec3& j : pose.joints_in_world()) joints.push_back({j.x(), j.y(), j.z()});
  json points = json::array();
  for (int i = 0; i < 17; ++i) points.push_back({300.0 + 3 * i, 200.0 + 5 * i, i == 3 ? 0.0 : 0.8});
  return {
      {"format", "holistic-scene/1"},
      {"x_top_level", {{"keep", true}, {"list", {1, 2, 3}}}},
      {"image", {{"path", "img.jpg"}, {"width", 730}, {"height", 530}}},
      {"camera",
       {{"K", {{529.5, 0, 365}, {0, 529.5, 265}, {0, 0, 1}}},
        {"cam_from_world", mat_json(cam_from_world_from_pitch_roll(0.1, -0.05))},
        {"pitch", 0.1},
        {"roll", -0.05},
        {"pose_std", {{"angle_rad", 0.05}, {"height_m", 0.1}}},
        {"x_distortion", {0.01, -0.002}}}},
      {"layout", {{"box3d", box_json({0, 3, 0.1}, {5, 6, 2.8}, 0.0)}}},
      {"objects",
       {{{"id", "o1"},
         {"label", "chair"},
         {"bbox2d", {100, 200, 180, 330}},
         {"score", 0.93},
         {"box3d", box_json({-0.8, 2.6, -0.9}, {0.5, 0.55, 0.85}, 0.3)},
         {"box3d_std", {{"center_m", {0.25, 0.35, 0.08}}, {"size_log", 0.09}}},
         {"source", "detected"},
         {"x_note", "kept"}},
        {{"id", "o2"},
         {"label", "desk"},
         {"bbox2d", {300, 180, 560, 340}},
         {"box3d",
          {{"center", {0.5, 3.2, -0.95}}, {"size", {1.3, 0.7, 0.75}}, {"yaw", 1.0}, {"x_box", 1}}}},
        {{"id", "o3"},
         {"label", "laptop"},
         {"source", "top_down"},
         {"box3d", box_json({0.5, 3.1, -0.45}, {0.34, 0.25, 0.2}, 1.0)}}}},
      {"humans",
       {{{"id", "h1"},
         {"keypoints2d", {{"layout", "coco17"}, {"points", points}}},
         {"joints3d", joints},
         {"pelvis_std_m", {0.0, 0.0, 0.0}},
         {"actions", {{"sit", 0.9}, {"read", 0.6}}},
         {"x_tracker", 7}}}},
      {"relations",
       {{"support",
         {{{"child", "o1"}, {"parent", "floor"}},
          {{"child", "o3"}, {"parent", "o2"}, {"x_confidence", 0.5}},
          {{"child", "h1"}, {"parent", "floor"}}}},
        {"hoi", {{{"human", "h1"}, {"action", "sit"}, {"object", "o1"}}}},
        {"x_rel", "kept"}}},
      {"energy", {{"total", 12.5}, {"terms", {{"support", 1.25}, {"hoi", 3.0}}}}},
      {"meta", {{"tool", "holistic 0.1.0"}, {"seed", 1}}}};
}

// Equal documents, numbers within `tol` (joints3d pass through from_joints).
::testing::AssertionResult json_near(const json& a, const json& b, const std::string& path = "",
                                     double tol = 1e-9) {
  if (a.is_number() && b.is_number()) {
    if (std::abs(a.get<double>() - b.get<double>()) <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << path << ": " << a << " vs " << b;
  }
  if (a.type() != b.type())
    return ::testing::AssertionFailure() << path << ": " << a << " vs " << b;
  if (a.is_array() || a.is_object()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << path << ": sizes differ";
    if (a.is_array()) {
      for (size_t i = 0; i < a.size(); ++i) {
        auto r = json_near(a[i], b[i], path + "/" + std::to_string(i), tol);
        if (!r) return r;
      }
    } else {
      for (const auto& [k, v] : a.items()) {
        if (!b.contains(k)) return ::testing::AssertionFailure() << path << ": no key " << k;
        auto r = json_near(v, b[k], path + "/" + k, tol);
        if (!r) return r;
      }
    }
    return ::testing::AssertionSuccess();
  }
  if (a == b) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << path << ": " << a << " vs " << b;
}

TEST(SceneIo, CompleteDocumentRoundTrips) {
  const json doc = complete_doc();
  const Scene s = parse_scene_json(doc, "in.json");
  EXPECT_TRUE(json_near(scene_to_json(s), doc));
  // Through text and back as well: the second trip changes nothing.
  const std::string text = scene_to_json(s).dump(2);
  EXPECT_EQ(text, scene_to_json(s).dump(2));  // deterministic
  EXPECT_TRUE(json_near(scene_to_json(parse_scene_text(text, "t.json")), doc));
}

TEST(SceneIo, ReadsEveryField) {
  const Scene s = parse_scene_json(complete_doc(), "in.json");
  ASSERT_TRUE(s.image);
  EXPECT_EQ(s.image->width, 730);
  EXPECT_EQ(s.image->path, "img.jpg");
  EXPECT_DOUBLE_EQ(s.camera.K(0, 2), 365);
  EXPECT_TRUE(s.has_rotation);
  EXPECT_TRUE(s.camera.cam_from_world.isApprox(cam_from_world_from_pitch_roll(0.1, -0.05)));
  ASSERT_TRUE(s.layout);
  EXPECT_DOUBLE_EQ(s.layout->size.z(), 2.8);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].category, CategoryTable::builtin().find("chair"));
  EXPECT_DOUBLE_EQ(s.objects[0].bbox2d->x2, 180);
  EXPECT_DOUBLE_EQ(s.objects[0].score, 0.93);
  EXPECT_DOUBLE_EQ(s.objects[1].score, 1.0);
  EXPECT_FALSE(s.objects[2].bbox2d);
  EXPECT_EQ(s.objects[2].source, "top_down");
  ASSERT_TRUE(s.objects[0].box3d_std);
  EXPECT_EQ(s.objects[0].box3d_std->center_m, Vec3(0.25, 0.35, 0.08));
  EXPECT_DOUBLE_EQ(s.objects[0].box3d_std->size_log, 0.09);
  EXPECT_FALSE(s.objects[1].box3d_std);  // absent: infer's default spreads
  ASSERT_TRUE(s.camera_std);
  EXPECT_DOUBLE_EQ(s.camera_std->angle_rad, 0.05);
  EXPECT_DOUBLE_EQ(s.camera_std->height_m, 0.1);
  EXPECT_DOUBLE_EQ(s.objects[2].box3d->yaw, 1.0);
  ASSERT_EQ(s.humans.size(), 1u);
  const SceneHuman& h = s.humans[0];
  EXPECT_EQ(h.keypoint_layout, KeypointLayout::kCoco17);
  EXPECT_EQ(h.keypoints_raw.size(), 17u);
  EXPECT_EQ(h.keypoints.uv[kPelvis], Vec2(334.5, 257.5));  // mid of COCO 11 and 12
  ASSERT_TRUE(h.pose);
  EXPECT_NEAR(h.pose->yaw, -1.9, 1e-12);
  EXPECT_DOUBLE_EQ(h.actions.at("read"), 0.6);
  ASSERT_TRUE(h.pelvis_std_m);
  EXPECT_EQ(*h.pelvis_std_m, Vec3::Zero());  // not evidence
  EXPECT_EQ(s.support.size(), 3u);
  EXPECT_EQ(s.support[1].parent, "o2");
  EXPECT_EQ(s.hoi[0].object, "o1");
  EXPECT_DOUBLE_EQ(*s.energy_total, 12.5);
  EXPECT_DOUBLE_EQ(s.energy_terms.at("hoi"), 3.0);
  EXPECT_EQ(s.meta["seed"], 1);
  EXPECT_EQ(s.find_object("o3"), 2);
  EXPECT_EQ(s.find_object("h1"), -1);
  EXPECT_EQ(s.find_human("h1"), 0);
}

TEST(SceneIo, EditsKeepUnknownKeysOfSurvivingEntries) {
  Scene s = parse_scene_json(complete_doc(), "in.json");
  s.objects.erase(s.objects.begin() + 1);  // o2 goes, with the relation naming it
  s.support.erase(s.support.begin() + 1);
  SceneObject lamp;
  lamp.id = "o4";
  lamp.label = "lamp";
  lamp.score = 0.5;
  s.objects.push_back(lamp);
  s.energy_total.reset();
  const json out = scene_to_json(s);
  ASSERT_EQ(out["objects"].size(), 3u);
  EXPECT_EQ(out["objects"][0]["x_note"], "kept");
  EXPECT_EQ(out["objects"][2]["id"], "o4");
  EXPECT_EQ(out["objects"][2]["score"], 0.5);
  EXPECT_FALSE(out["objects"][2].contains("bbox2d"));
  EXPECT_FALSE(out["objects"][1].contains("score"));  // absent stays absent
  EXPECT_EQ(out["relations"]["support"].size(), 2u);
  EXPECT_EQ(out["relations"]["x_rel"], "kept");
  EXPECT_FALSE(out["energy"].contains("total"));
  EXPECT_EQ(out["x_top_level"]["keep"], true);
  EXPECT_EQ(out["camera"]["x_distortion"][0], 0.01);
}

TEST(SceneIo, CameraRotationSources) {
  json doc = complete_doc();
  doc["camera"].erase("cam_from_world");
  Scene s = parse_scene_json(doc, "in.json");
  EXPECT_TRUE(s.has_rotation);
  EXPECT_TRUE(s.camera.cam_from_world.isApprox(cam_from_world_from_pitch_roll(0.1, -0.05)));
  doc["camera"].erase("pitch");
  doc["camera"].erase("roll");
  s = parse_scene_json(doc, "in.json");
  EXPECT_FALSE(s.has_rotation);
  EXPECT_TRUE(s.camera.cam_from_world.isApprox(level_cam_from_world()));
  const json out = scene_to_json(s);  // an assumed level camera is not written down
  EXPECT_FALSE(out["camera"].contains("cam_from_world"));
  EXPECT_FALSE(out["camera"].contains("pitch"));
}

TEST(SceneIo, LenientWhereTheSpecAllows) {
  json doc = complete_doc();
  doc["humans"][0]["actions"]["x_dance"] = 0.2;  // unknown action labels are kept
  doc["objects"][0]["score"] = nullptr;          // null is "not given"
  const Scene s = parse_scene_json(doc, "in.json");
  EXPECT_DOUBLE_EQ(s.humans[0].actions.at("x_dance"), 0.2);
  EXPECT_DOUBLE_EQ(s.objects[0].score, 1.0);
  // Image size is only required with 2D quantities.
  json plain = {{"format", "holistic-scene/1"},
                {"camera", doc["camera"]},
                {"objects", {{{"id", "a"}, {"label", "spaceship"}}}}};
  const Scene p = parse_scene_json(plain, "in.json");
  EXPECT_EQ(p.objects[0].category, CategoryTable::builtin().unknown_index());
  EXPECT_FALSE(p.image);
}

// One bad-input case of the spec: an edit of the complete document, and the JSON path
// and reason the message must name.
struct BadCase {
  const char* name;
  std::function<void(json&)> edit;
  const char* path;
  const char* reason;
};

void set(json& d, const char* p, json v) { d[Ptr(p)] = std::move(v); }
void erase(json& d, const char* parent, const char* key) { d[Ptr(parent)].erase(key); }

// clang-format off: one case per line reads as a table.
const BadCase kBadCases[] = {
    {"MissingFormat", [](json& d) { d.erase("format"); }, "/format", "missing required field"},
    {"UnknownFormat", [](json& d) { d["format"] = "holistic-scene/2"; }, "/format",
     "unknown format \"holistic-scene/2\""},
    {"FormatNotString", [](json& d) { d["format"] = 1; }, "/format",
     "expected a string, got a number"},
    {"MissingCamera", [](json& d) { d.erase("camera"); }, "/camera", "missing required field"},
    {"MissingK", [](json& d) { erase(d, "/camera", "K"); }, "/camera/K", "missing required field"},
    {"KWrongRows",
     [](json& d) {
       set(d, "/camera/K", {{1, 0, 0}, {0, 1, 0}});
     },
     "/camera/K", "expected 3 elements, got 2"},
    {"KNotNumber", [](json& d) { set(d, "/camera/K/0/0", "500"); }, "/camera/K/0/0",
     "expected a number, got a string"},
    {"KNaN", [](json& d) { set(d, "/camera/K/0/2", NAN); }, "/camera/K/0/2",
     "number is not finite"},
    {"KZeroFocal", [](json& d) { set(d, "/camera/K/1/1", 0); }, "/camera/K/1/1",
     "fy must be positive"},
    {"KSkew", [](json& d) { set(d, "/camera/K/0/1", 2); }, "/camera/K", "expected the form"},
    {"RotationNotOrthonormal", [](json& d) { set(d, "/camera/cam_from_world/0/0", 1.5); },
     "/camera/cam_from_world", "not a rotation"},
    {"RotationReflection",
     [](json& d) {
       set(d, "/camera/cam_from_world", {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}});
     },
     "/camera/cam_from_world", "det = -1"},
    {"RotationShortRow",
     [](json& d) {
       set(d, "/camera/cam_from_world/1", {1, 0});
     },
     "/camera/cam_from_world/1", "expected 3 elements, got 2"},
    {"PitchNotNumber",
     [](json& d) {
       erase(d, "/camera", "cam_from_world");
       set(d, "/camera/pitch", "up");
     },
     "/camera/pitch", "expected a number"},
    {"ImageMissingWith2D", [](json& d) { d.erase("image"); }, "/image",
     "needed because /objects/0/bbox2d"},
    {"ImageWidthFraction", [](json& d) { set(d, "/image/width", 730.5); }, "/image/width",
     "whole number"},
    {"ImageHeightZero", [](json& d) { set(d, "/image/height", 0); }, "/image/height",
     "between 1 and"},
    {"ImageWidthMissing", [](json& d) { erase(d, "/image", "width"); }, "/image/width",
     "missing required field"},
    {"LayoutWithoutBox", [](json& d) { d["layout"] = json::object(); }, "/layout/box3d",
     "missing required field"},
    {"BoxSizeZero", [](json& d) { set(d, "/layout/box3d/size/2", 0); }, "/layout/box3d/size/2",
     "must be positive"},
    {"BoxCenterShort",
     [](json& d) {
       set(d, "/objects/0/box3d/center", {1, 2});
     },
     "/objects/0/box3d/center", "expected 3 elements, got 2"},
    {"BoxYawMissing", [](json& d) { erase(d, "/objects/1/box3d", "yaw"); }, "/objects/1/box3d/yaw",
     "missing required field"},
    {"BoxYawInfinite", [](json& d) { set(d, "/objects/1/box3d/yaw", INFINITY); },
     "/objects/1/box3d/yaw", "not finite"},
    {"ObjectsNotArray", [](json& d) { d["objects"] = json::object(); }, "/objects",
     "expected an array, got an object"},
    {"ObjectNotObject", [](json& d) { set(d, "/objects/2", "o3"); }, "/objects/2",
     "expected an object, got a string"},
    {"ObjectMissingId", [](json& d) { erase(d, "/objects/1", "id"); }, "/objects/1/id",
     "missing required field"},
    {"ObjectIdNotString", [](json& d) { set(d, "/objects/1/id", 7); }, "/objects/1/id",
     "expected a string"},
    {"DuplicateObjectId", [](json& d) { set(d, "/objects/1/id", "o1"); }, "/objects/1/id",
     "duplicate id \"o1\""},
    {"IdOfObjectAndHuman", [](json& d) { set(d, "/humans/0/id", "o2"); }, "/humans/0/id",
     "duplicate id \"o2\""},
    {"ReservedId", [](json& d) { set(d, "/objects/2/id", "floor"); }, "/objects/2/id", "reserved"},
    {"MissingLabel", [](json& d) { erase(d, "/objects/0", "label"); }, "/objects/0/label",
     "missing required field"},
    {"BboxWrongLength",
     [](json& d) {
       set(d, "/objects/0/bbox2d", {1, 2, 3});
     },
     "/objects/0/bbox2d", "expected 4 elements, got 3"},
    {"BboxX1NotLessThanX2",
     [](json& d) {
       set(d, "/objects/0/bbox2d", {120, 10, 80, 50});
     },
     "/objects/0/bbox2d", "x1 (120) must be less than x2 (80)"},
    {"BboxY1NotLessThanY2",
     [](json& d) {
       set(d, "/objects/1/bbox2d", {1, 50, 80, 50});
     },
     "/objects/1/bbox2d", "y1 (50) must be less than y2 (50)"},
    {"BboxNotNumber", [](json& d) { set(d, "/objects/0/bbox2d/3", true); }, "/objects/0/bbox2d/3",
     "expected a number, got a boolean"},
    {"ScoreAboveOne", [](json& d) { set(d, "/objects/0/score", 1.5); }, "/objects/0/score",
     "must be in [0, 1]"},
    {"UnknownSource", [](json& d) { set(d, "/objects/0/source", "guessed"); }, "/objects/0/source",
     "\"detected\" or \"top_down\""},
    {"UnknownKeypointLayout", [](json& d) { set(d, "/humans/0/keypoints2d/layout", "coco18"); },
     "/humans/0/keypoints2d/layout", "unknown keypoint layout \"coco18\""},
    {"WrongPointCount", [](json& d) { d[Ptr("/humans/0/keypoints2d/points")].erase(16); },
     "/humans/0/keypoints2d/points", "has 17 points, got 16"},
    {"PointWithoutScore",
     [](json& d) {
       set(d, "/humans/0/keypoints2d/points/3", {1, 2});
     },
     "/humans/0/keypoints2d/points/3", "expected 3 elements, got 2"},
    {"PointScoreAboveOne", [](json& d) { set(d, "/humans/0/keypoints2d/points/3/2", 2); },
     "/humans/0/keypoints2d/points/3/2", "score must be in [0, 1]"},
    {"Joints3dCount", [](json& d) { d[Ptr("/humans/0/joints3d")].erase(0); }, "/humans/0/joints3d",
     "expected 17 elements, got 16"},
    {"Joints3dNull", [](json& d) { set(d, "/humans/0/joints3d/4/1", nullptr); },
     "/humans/0/joints3d/4/1", "expected a number, got null"},
    {"ActionAboveOne", [](json& d) { set(d, "/humans/0/actions/sit", 1.2); },
     "/humans/0/actions/sit", "must be in [0, 1]"},
    {"ActionsNotObject", [](json& d) { set(d, "/humans/0/actions", {"sit"}); }, "/humans/0/actions",
     "expected an object, got an array"},
    {"SupportUnknownChild", [](json& d) { set(d, "/relations/support/0/child", "o9"); },
     "/relations/support/0/child", "unknown id \"o9\""},
    {"SupportUnknownParent", [](json& d) { set(d, "/relations/support/0/parent", "ceiling"); },
     "/relations/support/0/parent", "unknown id \"ceiling\""},
    {"SupportParentIsHuman", [](json& d) { set(d, "/relations/support/0/parent", "h1"); },
     "/relations/support/0/parent", "is a human"},
    {"SupportSelf", [](json& d) { set(d, "/relations/support/1/parent", "o3"); },
     "/relations/support/1", "cannot support itself"},
    {"SupportMissingParent", [](json& d) { erase(d, "/relations/support/2", "parent"); },
     "/relations/support/2/parent", "missing required field"},
    {"HoiUnknownHuman", [](json& d) { set(d, "/relations/hoi/0/human", "h9"); },
     "/relations/hoi/0/human", "unknown id \"h9\""},
    {"HoiHumanIsObject", [](json& d) { set(d, "/relations/hoi/0/human", "o1"); },
     "/relations/hoi/0/human", "is an object, not a human"},
    {"HoiUnknownObject", [](json& d) { set(d, "/relations/hoi/0/object", "o9"); },
     "/relations/hoi/0/object", "unknown id \"o9\""},
    {"EnergyTermNotNumber", [](json& d) { set(d, "/energy/terms/hoi", "3"); }, "/energy/terms/hoi",
     "expected a number"},
    {"EnergyTotalNaN", [](json& d) { set(d, "/energy/total", NAN); }, "/energy/total",
     "number is not finite"},
    {"MetaNotObject", [](json& d) { d["meta"] = 3; }, "/meta", "expected an object, got a number"},
    {"BoxStdNegative", [](json& d) { set(d, "/objects/0/box3d_std/center_m/1", -0.1); },
     "/objects/0/box3d_std/center_m/1", "a standard deviation must be >= 0"},
    {"BoxStdMissingSize", [](json& d) { d["objects"][0]["box3d_std"].erase("size_log"); },
     "/objects/0/box3d_std/size_log", "missing required field"},
    {"PelvisStdShort", [](json& d) { set(d, "/humans/0/pelvis_std_m", json::array({0.1, 0.1})); },
     "/humans/0/pelvis_std_m", "expected 3 elements"},
    {"CameraStdNegative", [](json& d) { set(d, "/camera/pose_std/height_m", -1.0); },
     "/camera/pose_std/height_m", "a standard deviation must be >= 0"},
};
// clang-format on

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, NamesFilePathAndReason) {
  const BadCase& c = GetParam();
  json doc = complete_doc();
  c.edit(doc);
  try {
    parse_scene_json(doc, "in.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "in.json");
    EXPECT_EQ(e.json_path(), c.path) << e.what();
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()), "in.json: " + std::string(c.path) + ": " + e.reason());
  }
}

INSTANTIATE_TEST_SUITE_P(Spec, BadInput, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return std::string(info.param.name); });

// Runs the text reader and returns the error, failing the test when there is none.
InputError text_error(const std::string& text) {
  try {
    parse_scene_text(text, "in.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return InputError("", "", "");
}

TEST(SceneIoText, NotJsonGivesLineAndColumn) {
  const InputError e = text_error("{\n  \"format\": \"holistic-scene/1\",\n  oops\n}");
  EXPECT_EQ(e.json_path(), "");
  EXPECT_NE(e.reason().find("line 3, column 3"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("in.json: not valid JSON", 0), 0u) << e.what();
  EXPECT_NE(text_error("").reason().find("line 1, column 1"), std::string::npos);
  EXPECT_NE(text_error("{\"a\": [1, 2,]}").reason().find("line 1, column 13"), std::string::npos);
}

// A binary file given as a document (a photo): the reason shows its bytes as \xNN, so the
// message is printable and can go into summary.json.
TEST(SceneIoText, BinaryInputGivesAPrintableReason) {
  const InputError e = text_error(std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF", 10));
  EXPECT_NE(e.reason().find("\\xFF"), std::string::npos) << e.what();
  for (const unsigned char c : std::string(e.what())) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << int(c);
}

TEST(SceneIoText, NanLiteralIsNotJson) {
  const InputError e = text_error("{\"format\": \"holistic-scene/1\",\n \"meta\": {\"x\": NaN}}");
  EXPECT_NE(e.reason().find("line 2, column 16"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("/meta/x"), std::string::npos) << e.what();
}

TEST(SceneIoText, LiteralTooLargeForADouble) {
  json doc = complete_doc();
  doc[Ptr("/objects/0/bbox2d/2")] = 123456.789;
  std::string text = doc.dump(2);
  text.replace(text.find("123456.789"), 10, "1e400");
  const InputError e = text_error(text);
  EXPECT_EQ(e.json_path(), "/objects/0/bbox2d/2") << e.what();
  EXPECT_NE(e.reason().find("not finite"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("1e400"), std::string::npos) << e.what();
  EXPECT_EQ(text_error("[-1e400]").json_path(), "/0");
}

TEST(SceneIoText, DuplicateKey) {
  const InputError e = text_error(R"({"format": "holistic-scene/1", "format": "x"})");
  EXPECT_EQ(e.json_path(), "/format");
  EXPECT_NE(e.reason().find("duplicate key"), std::string::npos);
}

TEST(SceneIoText, DeepNestingIsAnErrorNotACrash) {
  const std::string deep(100000, '[');
  InputError e = text_error("{\"format\": \"holistic-scene/1\", \"meta\": {\"x\": " + deep +
                            std::string(100000, ']') + "}}");
  EXPECT_EQ(e.json_path().rfind("/meta/x/0/0/0", 0), 0u) << e.json_path().substr(0, 40);
  EXPECT_NE(e.reason().find("nested deeper than 64"), std::string::npos);
  e = text_error(deep);  // unterminated as well
  EXPECT_NE(e.reason().find("nested deeper"), std::string::npos);
  // Objects within the limit still parse.
  EXPECT_NO_THROW(parse_scene_text(
      "{\"format\": \"holistic-scene/1\", \"camera\": {\"K\": [[1,0,0],[0,1,0],[0,0,1]]}, "
      "\"meta\": {\"x\": " +
          std::string(60, '[') + std::string(60, ']') + "}}",
      "in.json"));
}

// The documented limits (scene/scene.h): a document with more objects or people than a
// scene may hold is refused at the list, before any entry is read.
TEST(SceneIoText, ObjectAndPeopleLimits) {
  const std::string head =
      "{\"format\": \"holistic-scene/1\", \"camera\": {\"K\": [[1,0,0],[0,1,0],[0,0,1]]}, ";
  auto list = [](const char* prefix, int n) {
    std::string out = "[";
    for (int i = 0; i < n; ++i)
      out += std::string(i ? ", " : "") + "{\"id\": \"" + prefix + std::to_string(i) + "\", \"label\": \"chair\"}";
    return out + "]";
  };
  EXPECT_NO_THROW(parse_scene_text(head + "\"objects\": " + list("o", kMaxSceneObjects) + "}", "in.json"));
  InputError e = text_error(head + "\"objects\": " + list("o", kMaxSceneObjects + 1) + "}");
  EXPECT_EQ(e.json_path(), "/objects");
  EXPECT_NE(e.reason().find("at most 500"), std::string::npos) << e.what();
  // People need no field but the id.
  auto people = [](int n) {
    std::string out = "[";
    for (int i = 0; i < n; ++i) out += std::string(i ? ", " : "") + "{\"id\": \"h" + std::to_string(i) + "\"}";
    return out + "]";
  };
  EXPECT_NO_THROW(parse_scene_text(head + "\"humans\": " + people(kMaxSceneHumans) + "}", "in.json"));
  e = text_error(head + "\"humans\": " + people(kMaxSceneHumans + 1) + "}");
  EXPECT_EQ(e.json_path(), "/humans");
  EXPECT_NE(e.reason().find("people"), std::string::npos) << e.what();
}

// The JSON boundary that configs and adapters share with scene documents.
TEST(SceneIoText, SharedJsonDocumentLimits) {
  EXPECT_EQ(parse_json_document(R"({"a": [1, 2.5]})", "c.json"), json::parse(R"({"a": [1, 2.5]})"));
  try {
    parse_json_document(R"({"seed": 1, "seed": 2})", "c.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.json");
    EXPECT_EQ(e.json_path(), "/seed");
  }
  try {
    parse_json_document(std::string(100000, '['), "c.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("nested deeper than 64"), std::string::npos) << e.what();
  }
}

TEST(SceneIoText, RootMustBeAnObject) {
  const InputError e = text_error("[1, 2]");
  EXPECT_EQ(e.json_path(), "");
  EXPECT_NE(e.reason().find("must be a JSON object, got an array"), std::string::npos);
}

// A fresh folder per test, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    static int n = 0;
    path = fs::temp_directory_path() /
           ("holistic_scene_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename());
    return out;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneFiles, ReadAndWrite) {
  TempDir dir;
  const std::string path = (dir.path / "scene.json").string();
  const Scene s = parse_scene_json(complete_doc(), "in.json");
  write_scene_file(path, s);
  write_scene_file(path, s);  // overwriting is fine, and gives the same bytes
  EXPECT_EQ(dir.files(), std::vector<std::string>{"scene.json"});
  const std::string text = slurp(path);
  EXPECT_EQ(text, scene_to_text(s));
  // The readable layout is the same document as dump(2), numbers on fewer lines.
  EXPECT_EQ(nlohmann::json::parse(text), scene_to_json(s));
  EXPECT_NE(text.find("\"center\": [-0.8, 2.6, -0.9]"), std::string::npos);
  EXPECT_TRUE(json_near(scene_to_json(read_scene_file(path)), complete_doc()));
}

TEST(SceneFiles, MissingAndOversizedFiles) {
  TempDir dir;
  try {
    read_scene_file((dir.path / "none.json").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.json: cannot open"), std::string::npos);
  }
  EXPECT_THROW(read_scene_file(dir.path.string()), InputError);  // a folder
  // A sparse file over the limit is refused from its size, without reading it.
  const fs::path big = dir.path / "big.json";
  std::ofstream(big).put('{');
  fs::resize_file(big, (std::uintmax_t{257} << 20));
  try {
    read_scene_file(big.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("larger than 256 MiB"), std::string::npos) << e.what();
  }
}

// Synced or not, a write is atomic against a failure: the two modes differ only in
// whether the data reach the disk before the rename.
class AtomicWrites : public ::testing::TestWithParam<Sync> {};

TEST_P(AtomicWrites, LeaveNothingOnFailure) {
  const Sync sync = GetParam();
  TempDir dir;
  const fs::path missing = dir.path / "no_such_folder" / "out.json";
  try {
    write_text_atomic(missing.string(), "{}", sync);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(missing.parent_path()));
  // Renaming onto a folder fails after the temp file exists: it must be removed.
  fs::create_directory(dir.path / "taken");
  EXPECT_THROW(write_text_atomic((dir.path / "taken").string(), "{}", sync), std::runtime_error);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"taken"});
  EXPECT_TRUE(fs::is_directory(dir.path / "taken"));
  // A scene that cannot be written leaves no file (and no partial one).
  Scene s = parse_scene_json(complete_doc(), "in.json");
  s.objects[0].box3d->center.x() = NAN;
  EXPECT_THROW(write_scene_file((dir.path / "nan.json").string(), s, sync), std::invalid_argument);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"taken"});
  // A good write replaces the old content whole and leaves no temporary beside it.
  const fs::path out = dir.path / "out.json";
  write_text_atomic(out.string(), "old", sync);
  write_text_atomic(out.string(), std::string(100000, 'x'), sync);
  EXPECT_EQ(slurp(out), std::string(100000, 'x'));
  std::vector<std::string> files = dir.files();
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"out.json", "taken"}));
}

// Several files written as one step: a failure on any leaves every path as it was,
// including files that existed before.
TEST_P(AtomicWrites, OfSeveralFilesAreAllOrNothing) {
  const Sync sync = GetParam();
  TempDir dir;
  const fs::path a = dir.path / "a.json", b = dir.path / "b.csv";
  write_texts_atomic({{a.string(), "new a"}, {b.string(), "new b"}}, sync);
  EXPECT_EQ(slurp(a), "new a");
  EXPECT_EQ(slurp(b), "new b");
  const fs::path nowhere = dir.path / "no_such_folder" / "c.json";
  EXPECT_THROW(
      write_texts_atomic({{a.string(), "newer a"}, {b.string(), "newer b"}, {nowhere.string(), "c"}}, sync),
      std::runtime_error);
  EXPECT_EQ(slurp(a), "new a");
  EXPECT_EQ(slurp(b), "new b");
  std::vector<std::string> files = dir.files();
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"a.json", "b.csv"}));
}

INSTANTIATE_TEST_SUITE_P(SceneFiles, AtomicWrites, ::testing::Values(Sync::kToDisk, Sync::kNone),
                         [](const ::testing::TestParamInfo<Sync>& info) {
                           return info.param == Sync::kToDisk ? "ToDisk" : "NoSync";
                         });

// Real COCO keypoints through the reader: pelvis lands between the hips, inside the box.
TEST(SceneRealData, CocoKeypoints) {
  HOLISTIC_REQUIRE_SHARED();
  const json coco =
      json::parse(slurp(testing::shared_dir() / "data/coco-keypoints/test_coco.json"));
  std::map<int, json> images;
  for (const json& im : coco["images"]) images[im["id"].get<int>()] = im;
  int checked = 0;
  for (const json& a : coco["annotations"]) {
    if (a["num_keypoints"].get<int>() == 0) continue;
    const json& im = images.at(a["image_id"].get<int>());
    json points = json::array();
    const auto& k = a["keypoints"];
    for (int i = 0; i < 17; ++i) {
      points.push_back({k[3 * i], k[3 * i + 1], k[3 * i + 2].get<int>() > 0 ? 1.0 : 0.0});
    }
    const json doc = {
        {"format", "holistic-scene/1"},
        {"image", {{"path", im["file_name"]}, {"width", im["width"]}, {"height", im["height"]}}},
        {"camera", {{"K", {{500, 0, 320}, {0, 500, 240}, {0, 0, 1}}}}},
        {"humans", {{{"id", "h"}, {"keypoints2d", {{"layout", "coco17"}, {"points", points}}}}}}};
    const Keypoints2 kp = parse_scene_json(doc, "coco").humans[0].keypoints;
    if (kp.confidence[kPelvis] == 0.0) continue;
    EXPECT_EQ(kp.uv[kPelvis], 0.5 * (kp.uv[kLeftHip] + kp.uv[kRightHip]));
    const auto& b = a["bbox"];
    EXPECT_GE(kp.uv[kPelvis].x(), b[0].get<double>() - 1);
    EXPECT_LE(kp.uv[kPelvis].x(), b[0].get<double>() + b[2].get<double>() + 1);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

}  // namespace
}  // namespace holistic
