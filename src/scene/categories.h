// The category table: per object category its typical size, whether it can contain other
// objects, which supporters it prefers, and which interactions it takes part in.
// Shipped as data/categories.json (compiled into the library).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "geometry/types.h"

namespace holistic {

struct Category {
  std::string name;
  Vec3 size_mean_m = Vec3(0.5, 0.5, 0.5);  // full extents x (width), y (depth), z (height)
  Vec3 size_std_m = Vec3(0.25, 0.25, 0.25);
  bool container = false;   // may hold other objects inside it (no collision penalty)
  bool small = false;       // hand-held sized (hold, top-down sampling)
  // Support prior p(parent | this category): parent names are "floor", "wall" or a
  // category name. Probabilities sum to 1.
  std::vector<std::pair<std::string, double>> support_prior;
  std::vector<std::string> interactions;  // action labels this category takes part in
  std::vector<std::string> aliases;       // other datasets' names for it
  // Height of the surface one sits on above the box's bottom, as a fraction of the box
  // height (a chair's box holds its backrest: about 0.4-0.5); 1 = sat on its top.
  // Optional in the table ("seat_height_fraction"), default 1.
  double seat_height_fraction = 1.0;
};

class CategoryTable {
 public:
  // The shipped table.
  static const CategoryTable& builtin();
  // Parses a table from the JSON text of data/categories.json; throws std::runtime_error
  // naming the JSON path on malformed input.
  static CategoryTable from_json_text(std::string_view text);
  // The same from a parsed document.
  static CategoryTable from_json(const nlohmann::json& doc);

  // Index of the category named `name` or having it as an alias (case-insensitive,
  // spaces/underscores/hyphens equivalent); the index of "unknown" when none matches.
  int find(std::string_view name) const;
  bool known(std::string_view name) const;
  int unknown_index() const { return unknown_; }
  const Category& operator[](int i) const { return categories_[i]; }
  int size() const { return static_cast<int>(categories_.size()); }

  // p(parent | child category) from the support prior; `parent` is "floor", "wall" or a
  // category name. A small floor value (1e-3) for pairs the prior does not list.
  double support_probability(int child, std::string_view parent) const;
  bool takes_part_in(int category, std::string_view action) const;

 private:
  class Builder;
  std::vector<Category> categories_;
  int unknown_ = 0;
  struct Spelling {
    std::string folded;  // trimmed, lower case, ' ' and '-' as '_'
    int category;
  };
  std::vector<Spelling> spellings_;  // every name and alias, in find()'s order
};

}  // namespace holistic
