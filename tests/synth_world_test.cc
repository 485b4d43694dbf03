// Synth layer, the two worlds (generator.h, SynthWorld): the default world's scenes stay
// as published, and the shifted world's sizes, cameras, statures and postures are not
// the model's tables (its physical consistency is checked in synth_test.cc with the
// default world's checks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "energy/hoi_prior.h"
#include "energy/prior.h"
#include "init/pose_library.h"
#include "scene/categories.h"
#include "scene/io.h"
#include "synth/generator.h"
#include "synth/world.h"

namespace holistic {
namespace {

SynthOptions shifted_options() {
  SynthOptions o;
  o.world = SynthWorld::kShifted;
  return o;
}

std::vector<SynthScene> scenes(int n, const SynthOptions& o = {}) {
  std::vector<SynthScene> out;
  for (int i = 0; i < n; ++i) out.push_back(generate_scene(o, i));
  return out;
}

TEST(SynthWorld, ShiftedScenesAreDeterministicAndSeedRangesCompose) {
  SynthOptions a = shifted_options();
  a.seed = 5;
  const SynthScene first = generate_scene(a, 3);
  EXPECT_EQ(first.truth_text, generate_scene(a, 3).truth_text);
  EXPECT_EQ(first.initial_text, generate_scene(a, 3).initial_text);
  SynthOptions b = shifted_options();
  b.seed = 8;
  EXPECT_EQ(first.truth_text, generate_scene(b, 0).truth_text);
  EXPECT_EQ(first.truth.meta.value("world", ""), "shifted");
  // Not the default world's scene of that seed.
  SynthOptions d;
  d.seed = 8;
  EXPECT_NE(first.truth_text, generate_scene(d, 0).truth_text);
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& text) {
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

TEST(SynthWorld, DefaultWorldScenesStayAsPublished) {
  // The published benchmark's scenes, pinned: the first 20 of seeds 1.. (gt, obs, init
  // of each) with the category table from SUN RGB-D and i3DB (2026-12-18) and the sit prior
  // measured to the seat's place under the pelvis (2026-12-22), its people at the stature
  // measured on i3DB's skeletons (2026-12-24), sitters placed by the sit prior measured to
  // the seat's front and at tables by the sit_at prior measured to the table's near edge
  // (2026-12-25). The default
  // world draws from the model's own tables, so this value changes, rightly, when
  // data/categories.json, data/hoi_priors.json or the pose library change: re-measure
  // docs/benchmark.md then and pin the new value. Nothing else may move it.
  EXPECT_EQ(SynthOptions{}.world, SynthWorld::kModelPriors);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (int i = 0; i < 20; ++i) {
    const SynthScene s = generate_scene(SynthOptions{}, i);
    h = fnv1a(fnv1a(fnv1a(h, s.truth_text), s.observations_text), s.initial_text);
  }
  EXPECT_EQ(h, 0xef4b7c95aaf1aac2ULL);
  // A few values of scene_000001, to see what moved when the checksum does.
  const Scene t = generate_scene(SynthOptions{}, 0).truth;
  EXPECT_DOUBLE_EQ(t.layout->size.x(), 5.391152071344862);
  ASSERT_EQ(t.objects[0].label, "table");
  EXPECT_DOUBLE_EQ(t.objects[0].box3d->size.z(), 0.99886750410428538);
  EXPECT_DOUBLE_EQ(t.objects[0].box3d->center.y(), 2.9864143850366029);
  EXPECT_DOUBLE_EQ(t.humans[0].pose->pelvis_in_world.x(), 0.29396158399326816);
  EXPECT_FALSE(t.meta.contains("world"));
}

// What a world's truth looks like to the model's priors, over `n` scenes.
struct WorldFigures {
  std::map<std::string, Vec3> mean_size;  // per category, metres
  std::map<std::string, int> count;
  double size_prior_nats = 0;             // the model's size energy at the truth, per furniture piece
  std::vector<double> camera_height_m, pitch_deg, roll_deg;
  std::vector<double> stature_m;          // standing people: head top to sole
  double library_distance_m = 0;          // standing and sitting people: mean joint distance
                                          // to init's template of their actions (size-normalised)
  // Sitters: the forward offset (person frame, m) from the pelvis to the sit prior's
  // anchor on their seat (its front) and to the sit_at prior's on their table (its edge).
  std::vector<double> seat_forward_m, table_forward_m;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

WorldFigures world_figures(const SynthOptions& options, int n) {
  const CategoryTable& cats = CategoryTable::builtin();
  WorldFigures f;
  int furniture = 0, posed = 0;
  for (int i = 0; i < n; ++i) {
    const SynthScene sc = generate_scene(options, i);
    const Scene& s = sc.truth;
    const double floor = s.layout->bottom_z();
    f.camera_height_m.push_back(-floor);
    double pitch, roll;
    pitch_roll_from_cam_from_world(s.camera.cam_from_world, &pitch, &roll);
    f.pitch_deg.push_back(pitch * 180 / M_PI);
    f.roll_deg.push_back(roll * 180 / M_PI);
    for (const SceneObject& o : s.objects) {
      f.mean_size.try_emplace(o.label, Vec3::Zero()).first->second += o.box3d->size;
      ++f.count[o.label];
      const Category& c = cats[o.category];
      if (c.small) continue;
      f.size_prior_nats += PriorTerm::size_energy(o.box3d->size, c.size_mean_m, c.size_std_m);
      ++furniture;
    }
    const HoiPriors& priors = HoiPriors::builtin();
    for (const HoiRelation& r : s.hoi) {
      const Action a = *parse_action(r.action);
      if (a != kSit && a != kSitAt) continue;
      const HumanPose& p = *s.humans[s.find_human(r.human)].pose;
      const SceneObject& o = s.objects[s.find_object(r.object)];
      const Vec3 anchor =
          priors[a].anchor_for(*o.box3d, cats[o.category].seat_height_fraction, p.joints_in_world(), p.yaw);
      const Vec3 d = anchor - p.pelvis_in_world;
      (a == kSit ? f.seat_forward_m : f.table_forward_m).push_back(std::cos(p.yaw) * d.x() + std::sin(p.yaw) * d.y());
    }
    for (const SceneHuman& h : s.humans) {
      const bool sitting = h.actions.count("sit") > 0, standing = h.actions.count("stand") > 0;
      if (!sitting && !standing) continue;
      const Joints3 j = h.pose->joints_in_world();
      if (standing) f.stature_m.push_back(j[kHeadTop].z() - floor);
      Action hands = kStand;
      for (Action a : {kUseLaptop, kRead, kCall, kHold})
        if (h.actions.count(std::string(action_name(a)))) hands = a;
      const Joints3 t = pose_template(sitting, hands);
      const Joints3& l = h.pose->joint_local;  // scale 1, yaw from the hips and shoulders
      double lt = 0, tt = 0;
      for (int k = 0; k < kNumJoints; ++k) lt += l[k].dot(t[k]), tt += t[k].dot(t[k]);
      double d = 0;
      for (int k = 0; k < kNumJoints; ++k) d += (l[k] * (tt / lt) - t[k]).norm();
      f.library_distance_m += d / kNumJoints;
      ++posed;
    }
  }
  for (auto& [label, size] : f.mean_size) size /= f.count[label];
  f.size_prior_nats /= furniture;
  f.library_distance_m /= posed;
  return f;
}

TEST(SynthWorld, ShiftedWorldIsNotTheModelsPriors) {
  const CategoryTable& cats = CategoryTable::builtin();
  const WorldFigures def = world_figures(SynthOptions{}, 200), sh = world_figures(shifted_options(), 200);
  auto table = [&](const char* label) { return cats[cats.find(label)].size_mean_m; };
  std::printf("[200 scenes, default | shifted] chair %.2f x %.2f x %.2f | %.2f x %.2f x %.2f "
              "(table %.2f x %.2f x %.2f); bed height %.2f | %.2f; size prior at the truth %.2f | %.2f nats per piece; cameras %.2f +- %.2f | "
              "%.2f +- %.2f m; standing %.2f +- %.3f | %.2f +- %.3f m; pose to the library %.3f | %.3f m\n",
              def.mean_size.at("chair").x(), def.mean_size.at("chair").y(), def.mean_size.at("chair").z(),
              sh.mean_size.at("chair").x(), sh.mean_size.at("chair").y(), sh.mean_size.at("chair").z(),
              table("chair").x(), table("chair").y(), table("chair").z(), def.mean_size.at("bed").z(),
              sh.mean_size.at("bed").z(), def.size_prior_nats, sh.size_prior_nats, mean(def.camera_height_m),
              stddev(def.camera_height_m), mean(sh.camera_height_m), stddev(sh.camera_height_m), mean(def.stature_m),
              stddev(def.stature_m), mean(sh.stature_m), stddev(sh.stature_m), def.library_distance_m,
              sh.library_distance_m);
  // Sizes. The default world's chairs are the table's (the inverse crime); the shifted
  // world's are office armchairs, more than a model std (0.12 m) off in depth and height.
  EXPECT_LT((def.mean_size.at("chair") - table("chair")).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_GT(sh.mean_size.at("chair").x() - table("chair").x(), 0.12);
  EXPECT_GT(sh.mean_size.at("chair").z() - table("chair").z(), 0.12);
  EXPECT_GT(sh.mean_size.at("bed").z() - table("bed").z(), 0.2);          // headboards
  EXPECT_GT(sh.mean_size.at("sofa").x() - table("sofa").x(), 0.15);       // three seats
  EXPECT_GT(sh.mean_size.at("shelf").z() - table("shelf").z(), 0.15);
  EXPECT_GT(sh.mean_size.at("night_stand").x() - table("night_stand").x(), 0.08);
  EXPECT_LT(sh.mean_size.at("coffee_table").z(), table("coffee_table").z());
  // Over all furniture, the model's size prior finds the shifted truth far less likely.
  EXPECT_GT(sh.size_prior_nats, 1.8 * def.size_prior_nats);
  // Cameras: low ones below the default's 1.0 m (a quarter of the scenes) and raised ones
  // above its 1.8 m; pitch and roll beyond -30..+5 and +-5 degrees.
  auto share = [](const std::vector<double>& v, auto pred) {
    return double(std::count_if(v.begin(), v.end(), pred)) / v.size();
  };
  EXPECT_GT(share(sh.camera_height_m, [](double h) { return h < 1.0; }), 0.15);
  EXPECT_GT(share(sh.camera_height_m, [](double h) { return h > 1.8; }), 0.1);
  EXPECT_GT(*std::min_element(sh.camera_height_m.begin(), sh.camera_height_m.end()), 0.8 - 1e-9);
  EXPECT_GT(stddev(sh.camera_height_m), 1.5 * stddev(def.camera_height_m));
  EXPECT_GT(share(sh.pitch_deg, [](double p) { return p < -30 || p > 5; }), 0.1);
  EXPECT_GT(share(sh.roll_deg, [](double r) { return std::abs(r) > 5; }), 0.1);
  // People: statures of real adults (shorter on average and wider than 1.75 m +- 5 %),
  // postures well away from init's templates (the default's 1.2 cm jitter stays close).
  // The survey mixture's spread by hand: 0.5 (0.07^2 + 0.075^2) + (0.14 / 2)^2 -> 0.101 m,
  // wider than the default's 5 % of 1.75 m (standing poses measure a little less).
  EXPECT_NEAR(stddev(sh.stature_m), 0.101, 0.01);
  EXPECT_GT(stddev(sh.stature_m), stddev(def.stature_m) + 0.01);
  EXPECT_LT(*std::min_element(sh.stature_m.begin(), sh.stature_m.end()),
            *std::min_element(def.stature_m.begin(), def.stature_m.end()) - 0.03);
  EXPECT_LT(def.library_distance_m, 0.03);
  EXPECT_GT(sh.library_distance_m, 2.5 * def.library_distance_m);
  // Where people sit: the default world's sitters at the model's priors' offsets (their
  // means, half their spread; chairs pushed back until they clear their table); the
  // shifted world's at its own (synth/world.h: 0.22 m behind the seat's front, 0.38 m
  // behind the table's edge, against the model's 0.278 and 0.30 m), and spread wider.
  const HoiPriors& priors = HoiPriors::builtin();
  const double seat_mean = priors[kSit].mean_m.x(), table_mean = priors[kSitAt].mean_m.x();
  EXPECT_NEAR(mean(def.seat_forward_m), seat_mean, 0.02);
  EXPECT_NEAR(mean(def.table_forward_m), table_mean, 0.03);
  EXPECT_LT(mean(sh.seat_forward_m), seat_mean - 0.03);
  EXPECT_GT(mean(sh.table_forward_m), table_mean + 0.05);
  EXPECT_GT(stddev(sh.seat_forward_m), 1.4 * stddev(def.seat_forward_m));
  EXPECT_GT(stddev(sh.table_forward_m), 1.4 * stddev(def.table_forward_m));
  std::printf("[sitters, default | shifted] pelvis to the seat's front %.3f +- %.3f | %.3f +- %.3f m (%zu | %zu); "
              "to the table's edge %.3f +- %.3f | %.3f +- %.3f m (%zu | %zu)\n",
              mean(def.seat_forward_m), stddev(def.seat_forward_m), mean(sh.seat_forward_m), stddev(sh.seat_forward_m),
              def.seat_forward_m.size(), sh.seat_forward_m.size(), mean(def.table_forward_m),
              stddev(def.table_forward_m), mean(sh.table_forward_m), stddev(sh.table_forward_m),
              def.table_forward_m.size(), sh.table_forward_m.size());
}

TEST(SynthWorld, ShiftedWorldHasItsOwnSizeForEveryCategoryItPlaces) {
  const CategoryTable& cats = CategoryTable::builtin();
  std::set<std::string> rows;
  for (const synth_detail::ShiftedSize& r : synth_detail::shifted_sizes()) {
    rows.insert(r.label);
    const int c = cats.find(r.label);
    ASSERT_GE(c, 0) << r.label << " is not a category the model knows";
    EXPECT_GT(std::strlen(r.source), 10u) << r.label;
    EXPECT_LT(r.min_z_m, r.max_z_m) << r.label;
    // Not the model's distribution: on some extent the mean is half a model spread off or
    // the spread differs by a fifth. (The model's spreads from SUN RGB-D are wide, 24 % of
    // the mean, wider than standardised furniture such as a dining table's height varies.)
    bool differs = false;
    for (int k = 0; k < 3; ++k)
      differs = differs || std::abs(r.mean_m[k] - cats[c].size_mean_m[k]) >= 0.5 * cats[c].size_std_m[k] ||
                std::abs(r.std_m[k] / cats[c].size_std_m[k] - 1.0) >= 0.2;
    EXPECT_TRUE(differs) << r.label;
    EXPECT_NE(Vec3(r.mean_m[0], r.mean_m[1], r.mean_m[2]), cats[c].size_mean_m) << r.label;
  }
  for (const SynthScene& sc : scenes(100, shifted_options()))
    for (const SceneObject& o : sc.truth.objects) EXPECT_EQ(rows.count(o.label), 1u) << o.label;
}

}  // namespace
}  // namespace holistic
