// The shipped category table as plain rows, generated at build time from
// data/categories.json by cmake/embed/category_rows.cc (internal to the scene library:
// CategoryTable::builtin() reads them, with the checks of CategoryTable::from_json).
// Field meanings and units are those of Category (scene/categories.h); support parents
// are in the order nlohmann::json lists an object's members (sorted by name).
#pragma once

namespace holistic::embedded {

struct SupportRow {
  const char* parent;
  double probability;
};

struct CategoryRow {
  const char* name;
  double size_mean_m[3];
  double size_std_m[3];
  bool container;
  bool small;
  double seat_height_fraction;
  const char* const* interactions;
  int num_interactions;
  const char* const* aliases;
  int num_aliases;
  const SupportRow* support;
  int num_support;
};

extern const CategoryRow kCategoryRows[];
extern const int kCategoryRowCount;

}  // namespace holistic::embedded
