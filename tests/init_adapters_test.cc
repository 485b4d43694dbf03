// The adapters' category names (init/adapters.h): every class name that real detections
// trained on NYU-40 or SUN RGB-D carry either maps onto a category of the table, or is
// room structure / unlabelled and left out, or is a person. Split from init_test.cc,
// which holds the adapters' file formats.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "init/adapters.h"
#include "scene/categories.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;

// NYU Depth v2's 40 classes (Gupta et al. 2013; the last three are the catch-alls) and
// SUN RGB-D's 37 (Song et al. 2015), as their label files spell them, plus "void".
const std::vector<std::string> kNyu40 = {
    "wall",    "floor",          "cabinet",    "bed",        "chair",          "sofa",     "table",
    "door",    "window",         "bookshelf",  "picture",    "counter",        "blinds",   "desk",
    "shelves", "curtain",        "dresser",    "pillow",     "mirror",         "floor mat", "clothes",
    "ceiling", "books",          "refridgerator", "television", "paper",       "towel",    "shower curtain",
    "box",     "whiteboard",     "person",     "night stand", "toilet",        "sink",     "lamp",
    "bathtub", "bag",            "otherstructure", "otherfurniture", "otherprop"};
const std::vector<std::string> kSunrgbd37 = {
    "wall",   "floor",  "cabinet", "bed",       "chair",    "sofa",     "table",      "door",   "window",
    "bookshelf", "picture", "counter", "blinds", "desk",     "shelves",  "curtain",    "dresser", "pillow",
    "mirror", "floor_mat", "clothes", "ceiling", "books",   "fridge",   "tv",         "paper",  "towel",
    "shower_curtain", "box", "whiteboard", "person", "night_stand", "toilet", "sink", "lamp", "bathtub", "bag"};

TEST(Categories, EveryNyuAndSunrgbdNameIsACategoryStructureOrAPerson) {
  ASSERT_EQ(kNyu40.size(), 40u);
  ASSERT_EQ(kSunrgbd37.size(), 37u);
  std::vector<std::string> names = kNyu40;
  names.insert(names.end(), kSunrgbd37.begin(), kSunrgbd37.end());
  names.push_back("void");
  const std::set<std::string> structure = {"wall", "floor", "ceiling", "otherstructure", "void"};
  const CategoryTable& table = CategoryTable::builtin();
  for (const std::string& name : names) {
    bool known = false;
    const std::string label = canonical_label(name, &known);
    if (structure.count(name)) {
      EXPECT_FALSE(known) << name;
      EXPECT_TRUE(is_structure_label(label)) << name;
    } else if (name == "person") {
      EXPECT_FALSE(known) << name;
      EXPECT_EQ(label, "person");
    } else {
      EXPECT_TRUE(known) << name << " has no category";
      EXPECT_NE(table.find(name), table.unknown_index()) << name;
      EXPECT_FALSE(is_structure_label(label)) << name;
    }
  }
  // A few mappings a user would check first.
  bool known = false;
  EXPECT_EQ(canonical_label("floor mat", &known), "floor_mat");
  EXPECT_EQ(canonical_label("shower curtain", &known), "curtain");
  EXPECT_EQ(canonical_label("refridgerator", &known), "refrigerator");
  EXPECT_EQ(canonical_label("television", &known), "tv");
  EXPECT_EQ(canonical_label("night stand", &known), "night_stand");
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(Categories, StructureAndPersonBoxesAreLeftOutUnlessAsked) {
  const fs::path d = fs::temp_directory_path() / "holistic_adapters_categories";
  fs::create_directories(d);
  write_file(d / "det.json",
             "[{\"bbox\": [10, 20, 50, 80], \"class\": \"chair\"}, {\"bbox\": [60, 20, 90, 80], \"class\": \"void\"},"
             " {\"bbox\": [0, 0, 300, 40], \"class\": \"otherstructure\"}, {\"bbox\": [100, 30, 140, 200], \"class\": "
             "\"person\"}, {\"bbox\": [200, 40, 240, 120], \"class\": \"mirror\"}, {\"bbox\": [0, 0, 320, 100], "
             "\"class\": \"Wall\"}]");
  ImportOptions o;
  o.detections_json = (d / "det.json").string();
  o.width = 320;
  o.height = 240;
  ImportReport rep;
  const Scene s = import_observations(o, d.string(), &rep);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].label, "chair");
  EXPECT_EQ(s.objects[1].label, "mirror");
  EXPECT_NE(s.objects[1].category, CategoryTable::builtin().unknown_index());
  int left_out = 0, person = 0;
  for (const std::string& w : rep.warnings) {
    left_out += w.find("left out (--keep-structure") != std::string::npos;
    person += w.find("is a person") != std::string::npos;
  }
  EXPECT_EQ(left_out, 3);  // void, otherstructure, Wall
  EXPECT_EQ(person, 1);

  o.keep_structure = true;
  rep = {};
  const Scene k = import_observations(o, d.string(), &rep);
  ASSERT_EQ(k.objects.size(), 5u);  // the person box is never furniture
  EXPECT_EQ(k.objects[1].label, "void");
  EXPECT_EQ(k.objects[1].category, CategoryTable::builtin().unknown_index());
  EXPECT_EQ(k.objects[4].label, "wall");
  fs::remove_all(d);
}

}  // namespace
}  // namespace holistic
