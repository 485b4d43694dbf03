// The prior tables and `holistic train priors` (learn/prior_training.h; a file of its own
// beside learn_test.cc, which holds the action detector and i3DB readers): the support
// prior, size derivation, SHA-256 and the text layout against hand computation; on the
// real data (skipped without ../shared): the shipped tables reproduced exactly, the i3DB
// sit offsets and seat heights plausible, every category sourced, and the SUN RGB-D
// samples fitting the new size table better than the hand-set one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "energy/hoi_prior.h"
#include "energy/prior.h"
#include "learn/json_layout.h"
#include "learn/prior_training.h"
#include "learn/sha256.h"
#include "learn/size_prior.h"
#include "learn/support_prior.h"
#include "scene/categories.h"
#include "shared_data.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path data_dir() { return testing::source_dir() / "data"; }

// ---- By hand -----------------------------------------------------------------------------

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the padding spills into a second block.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')), "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

TEST(JsonLayout, ShortOnOneLineLongBroken) {
  nlohmann::ordered_json v;
  v["b"] = {0.55, 0.57, 0.85};
  v["a"] = "x";
  EXPECT_EQ(layout_json(v), "{\"b\": [0.55, 0.57, 0.85], \"a\": \"x\"}\n");  // insertion order kept
  EXPECT_EQ(layout_json(v, 30), "{\n  \"b\": [0.55, 0.57, 0.85],\n  \"a\": \"x\"\n}\n");
  EXPECT_EQ(layout_json(v, 19), "{\n  \"b\": [\n    0.55,\n    0.57,\n    0.85\n  ],\n  \"a\": \"x\"\n}\n");
  EXPECT_EQ(round_to(0.0005, 3), 0.001);  // 0.0005 is 0.000500000000000000010...: rounds up, as printf does
  EXPECT_EQ(round_to(2.675, 2), 2.67);    // 2.67499999... in binary
  EXPECT_EQ(layout_json(nlohmann::ordered_json(round_to(-0.0001, 3))), "0.0\n");  // no "-0.0"
}

TEST(SupportPrior, ByHand) {
  const std::vector<SupportCategory> cats = {
      {"chair", {"seat"}, false}, {"table", {}, false}, {"cup", {}, true}, {"phone", {}, true}, {"unknown", {}, false}};
  const json counts = {{"chair", {{"floor", 8}, {"table", 1}, {"carpet", 3}}},
                       {"Seat", {{"floor", 2}}},
                       {"cup", {{"table", 5}, {"Wall", 1}}}};
  const std::vector<DerivedSupport> d = derive_support_priors(cats, counts);
  ASSERT_EQ(d.size(), 5u);
  // chair and Seat: floor 10, table 1 (carpet dropped); add-one over K = 2 parents.
  ASSERT_EQ(d[0].prior.size(), 2u);
  EXPECT_EQ(d[0].prior[0].first, "floor");
  EXPECT_DOUBLE_EQ(d[0].prior[0].second, 0.846154);  // 11 / 13
  EXPECT_DOUBLE_EQ(d[0].prior[1].second, 0.153846);  // 2 / 13
  EXPECT_EQ(d[0].from["children"], nlohmann::ordered_json({"Seat", "chair"}));
  EXPECT_EQ(d[0].from["counted"], 11);
  EXPECT_EQ(d[0].from["dropped_unmapped_supporters"], 3);
  // table: no counts, furniture fallback.
  EXPECT_EQ(d[1].from["method"], "fallback");
  EXPECT_EQ(d[1].prior, (std::vector<std::pair<std::string, double>>{{"floor", 0.9}, {"wall", 0.1}}));
  // phone: hand-held fallback, ties broken by name.
  EXPECT_EQ(d[3].prior, (std::vector<std::pair<std::string, double>>{{"desk", 0.45}, {"table", 0.45}, {"floor", 0.1}}));
  // cup: table 6/8, wall 2/8.
  EXPECT_DOUBLE_EQ(d[2].prior[0].second, 0.75);
  // unknown: every child: floor 10, table 6, wall 1 over 17 + 3.
  EXPECT_EQ(d[4].from["children"], "all");
  EXPECT_EQ(d[4].from["children_count"], 3);
  EXPECT_DOUBLE_EQ(d[4].prior[0].second, 0.55);
  // A name meaning two categories is refused.
  EXPECT_THROW(derive_support_priors({{"chair", {"seat"}, false}, {"stool", {"seat"}, false}}, counts),
               std::runtime_error);
  EXPECT_THROW(derive_support_priors(cats, json{{"chair", {{"floor", -1}}}}), std::runtime_error);
}

TEST(SizePrior, ByHand) {
  // Two published classes with height spreads of 10 % and 30 %: width and depth get 20 %.
  const json pub = {{"classes",
                     {{{"class", "bed"},
                       {"category", "bed"},
                       {"votenet_median", {{"lwh_m", {2.0, 1.5, 0.9}}}},
                       {"copy_paste_height", {{"half_mean_std_m", {0.5, 0.05}}}}},
                      {{"class", "sofa"},
                       {"category", "sofa"},
                       {"votenet_median", {{"lwh_m", {0.9, 2.0, 0.8}}}},
                       {"copy_paste_height", {{"half_mean_std_m", {0.4, 0.12}}}}}}}};
  const json hand = {{"sizes",
                      {{{"category", "cup"}, {"size_mean_m", {0.08, 0.08, 0.1}}, {"size_std_m", {0.02, 0.001, 0.03}}}}}};
  const SizePriors s = derive_size_priors(pub, hand, {"bed", "sofa", "cup"});
  EXPECT_NEAR(s.xy_relative_std, 0.2, 1e-12);
  const SizePrior& bed = s.by_category.at("bed");
  EXPECT_EQ(bed.mean_m, Vec3(1.5, 2.0, 1.0));  // x = w, y = l, z = 2 x the mean half height
  EXPECT_EQ(bed.std_m, Vec3(0.3, 0.4, 0.1));
  EXPECT_EQ(bed.from["method"], "published");
  const SizePrior& cup = s.by_category.at("cup");
  EXPECT_EQ(cup.mean_m, Vec3(0.08, 0.08, 0.1));
  EXPECT_EQ(cup.std_m, Vec3(0.02, 0.016, 0.03));  // y widened to 0.2 x 0.08
  EXPECT_EQ(cup.from["widened"], nlohmann::ordered_json({"y"}));
  // A category with no source, or a source naming no category, is an error.
  EXPECT_THROW(derive_size_priors(pub, hand, {"bed", "sofa", "cup", "lamp"}), std::runtime_error);
  EXPECT_THROW(derive_size_priors(pub, hand, {"bed", "sofa"}), std::runtime_error);
}

// ---- Real data ---------------------------------------------------------------------------

PriorTrainingOptions real_options() {
  PriorTrainingOptions o;
  o.data_dir = (testing::shared_dir() / "data").string();
  o.tables_dir = data_dir().string();
  return o;
}

TEST(TrainPriors, ReproducesTheShippedTablesExactly) {
  HOLISTIC_REQUIRE_SHARED();
  const PriorTrainingResult a = train_priors(real_options());
  EXPECT_TRUE(a.categories_text == slurp(data_dir() / "categories.json"))
      << "data/categories.json is stale: run `holistic train priors` (holistic train priors --check says where)";
  EXPECT_TRUE(a.hoi_priors_text == slurp(data_dir() / "hoi_priors.json"))
      << "data/hoi_priors.json is stale: run `holistic train priors`";
  const PriorTrainingResult b = train_priors(real_options());
  EXPECT_TRUE(a.categories_text == b.categories_text && a.hoi_priors_text == b.hoi_priors_text);
}

TEST(TrainPriors, SitOffsetsAndSeatHeightsFromI3dbArePlausible) {
  HOLISTIC_REQUIRE_SHARED();
  const PriorTrainingResult r = train_priors(real_options());
  const SitMeasurement& m = r.sit;
  std::printf("[priors] sitting frames: %d labelled, %d agreeing, %d settled, %zu over a seat, %d seat visits\n",
              m.labelled, m.agreeing, m.settled, m.frames.size(), m.episodes);
  std::printf("[priors] sit offset (anchor - pelvis, person frame) mean (%.3f, %.3f, %.3f) std (%.3f, %.3f, %.3f) m; "
              "pelvis %.3f +- %.3f m above the seat part\n",
              m.mean_m.x(), m.mean_m.y(), m.mean_m.z(), m.std_m.x(), m.std_m.y(), m.std_m.z(),
              m.pelvis_above_seat_mean_m, m.pelvis_above_seat_std_m);
  for (const I3dbSeatHeight& s : m.seats)
    std::printf("[priors]   %s %-9s %-6s seat top %.3f m of %.3f m: %.3f\n", s.recording.c_str(), s.object.c_str(),
                s.category.c_str(), s.seat_top_above_floor_m, s.box_height_m, s.fraction);
  // Both recordings, several seat visits, only settled frames.
  EXPECT_GE(m.episodes, 3);
  EXPECT_GE(m.frames.size(), 15u);
  EXPECT_LT(m.frames.size(), static_cast<size_t>(m.agreeing));
  std::map<std::string, int> per_recording;
  for (const I3dbSitFrame& f : m.frames) {
    ++per_recording[f.recording];
    // A sitter's hip joints are a hand's breadth above what they sit on.
    EXPECT_GE(f.pelvis_above_seat_m, 0.05) << f.recording << " frame " << f.frame;
    EXPECT_LE(f.pelvis_above_seat_m, 0.25) << f.recording << " frame " << f.frame;
  }
  EXPECT_EQ(per_recording.size(), 2u);
  EXPECT_GT(m.pelvis_above_seat_mean_m, 0.05);
  EXPECT_LT(m.pelvis_above_seat_mean_m, 0.25);
  // The anchor (box centre at the seat's height) within a seat's depth of the pelvis, below it.
  EXPECT_LT(std::abs(m.mean_m.x()), 0.3);
  EXPECT_LT(m.mean_m.z(), -0.05);
  EXPECT_GT(m.mean_m.z(), -0.25);
  // Chairs and sofas are sat on well below their box's top (the backrest), stools at it.
  for (const char* c : {"chair", "sofa"}) {
    ASSERT_TRUE(m.seat_fraction.count(c)) << c;
    EXPECT_GT(m.seat_fraction.at(c), 0.3) << c;
    EXPECT_LT(m.seat_fraction.at(c), 0.7) << c;
  }
  ASSERT_TRUE(m.seat_fraction.count("stool"));
  EXPECT_GT(m.seat_fraction.at("stool"), 0.85);
  // What the shipped table and prior say is what was measured.
  const CategoryTable& t = CategoryTable::builtin();
  EXPECT_DOUBLE_EQ(t[t.find("chair")].seat_height_fraction, m.seat_fraction.at("chair"));
  // The shipped sit height pools the measured visits with the hand-set prior, counted as
  // SitPriorOptions::hand_visits visits (hand computation of the pooled mean).
  const SitPriorOptions so;
  const double pooled = (m.episodes * m.mean_m.z() + so.hand_visits * so.hand_mean_m.z()) / (m.episodes + so.hand_visits);
  EXPECT_NEAR(HoiPriors::builtin()[kSit].mean_m.z(), pooled, 5e-4);
}

TEST(TrainPriors, EveryCategoryHasASource) {
  const json table = json::parse(slurp(data_dir() / "categories.json"));
  const json pub = json::parse(slurp(data_dir() / "sources" / "sunrgbd_sizes.json"));
  const json hand = json::parse(slurp(data_dir() / "sources" / "hand_priors.json"));
  std::map<std::string, std::string> published, hand_set;
  for (const json& c : pub["classes"]) {
    published[c["category"]] = c["class"];
    EXPECT_TRUE(pub["sources"].contains(c["votenet_median"]["source"].get<std::string>()));
    EXPECT_TRUE(pub["sources"].contains(c["copy_paste_height"]["source"].get<std::string>()));
  }
  for (const json& c : hand["sizes"]) hand_set[c["category"]] = c["source"];
  for (const auto& [k, s] : pub["sources"].items()) {
    EXPECT_FALSE(s.value("citation", "").empty()) << k;
    EXPECT_FALSE(s.value("what", "").empty()) << k;
  }
  ASSERT_GT(table["categories"].size(), 30u);
  for (const json& c : table["categories"]) {
    const std::string n = c["name"];
    const std::string method = c["size_from"]["method"];
    EXPECT_EQ(published.count(n) + hand_set.count(n), 1u) << n << ": one size source";
    EXPECT_EQ(method, published.count(n) ? "published" : "hand") << n;
    if (published.count(n)) {
      EXPECT_EQ(c["size_from"]["sunrgbd_class"], published[n]) << n;
    } else {
      EXPECT_EQ(hand_set[n], "hand") << n;
    }
    EXPECT_TRUE(c.contains("support_prior_from")) << n;
    const bool sits = c.contains("interactions") && c["interactions"].dump().find("\"sit\"") != std::string::npos;
    if (c.contains("seat_height_fraction")) {
      EXPECT_TRUE(sits) << n;
      EXPECT_TRUE(c["seat_height_from"]["method"] == "i3db" || c["seat_height_from"]["method"] == "hand") << n;
    }
  }
  EXPECT_EQ(published.size(), 10u);  // VoteNet's ten SUN RGB-D classes
}

// The hand-set sizes the table had before it was derived: the hand file's sizes and its
// record of the ten figures the published statistics replaced.
std::map<std::string, std::pair<Vec3, Vec3>> hand_set_sizes() {
  const json hand = json::parse(slurp(data_dir() / "sources" / "hand_priors.json"));
  std::map<std::string, std::pair<Vec3, Vec3>> out;
  const auto v = [](const json& a) { return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
  for (const char* key : {"sizes", "replaced_sizes"})
    for (const json& c : hand[key]) out[c["category"]] = {v(c["size_mean_m"]), v(c["size_std_m"])};
  return out;
}

TEST(TrainPriors, SunrgbdSamplesFitTheNewSizesBetter) {
  HOLISTIC_REQUIRE_SHARED();
  const auto scores = score_sunrgbd_sizes((testing::shared_dir() / "data/sunrgbd-samples/label").string(),
                                          slurp(data_dir() / "categories.json"));
  const auto old = hand_set_sizes();
  ASSERT_EQ(scores.size(), 17u);
  double e_old = 0, e_new = 0;
  for (const SampleSizeScore& s : scores) {
    ASSERT_TRUE(old.count(s.category)) << s.category;
    const double before = PriorTerm::size_energy(s.size_m, old.at(s.category).first, old.at(s.category).second);
    std::printf("[priors]   %s %-14s %-11s %.2f x %.2f x %.2f m: %6.2f -> %6.2f nats\n", s.file.c_str(),
                s.label.c_str(), s.category.c_str(), s.size_m.x(), s.size_m.y(), s.size_m.z(), before, s.energy);
    e_old += before / scores.size();
    e_new += s.energy / scores.size();
  }
  std::printf("[priors] SUN RGB-D samples: mean size energy %.2f (hand-set table) -> %.2f (derived)\n", e_old, e_new);
  EXPECT_LT(e_new, e_old);
}

}  // namespace
}  // namespace holistic
