#include "scene/categories.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "scene/actions.h"
#include "scene/category_rows.h"

namespace holistic {


namespace {

using nlohmann::json;

// Names match when equal after lower-casing and treating ' ', '_' and '-' alike, so
// "Night Stand", "night_stand" and "night-stand" are one category. Compared in place:
// find() runs for every label read and must not allocate.
char fold(char c) {
  if (c == ' ' || c == '-') return '_';
  if (c >= 'A' && c <= 'Z') return static_cast<char>(c - 'A' + 'a');
  return c;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// `s` trimmed and folded: the key find() compares against.
std::string folded_name(std::string_view s) {
  s = trim(s);
  std::string out(s.size(), '\0');
  for (size_t i = 0; i < s.size(); ++i) out[i] = fold(s[i]);
  return out;
}

bool same_name(std::string_view a, std::string_view b) {
  a = trim(a);
  b = trim(b);
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (fold(a[i]) != fold(b[i])) return false;
  }
  return true;
}

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw std::runtime_error("categories.json: " + path + ": " + reason);
}

const json& field(const json& obj, const std::string& path, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(path + "/" + key, "missing required field");
  return *it;
}

std::string get_string(const json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "expected a string");
  return v.get<std::string>();
}

bool get_bool(const json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "expected true or false");
  return v.get<bool>();
}

Vec3 get_size(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) fail(path, "expected an array of 3 numbers");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) fail(path + "/" + std::to_string(i), "expected a number");
    out[i] = v[i].get<double>();
  }
  return out;
}

std::vector<std::string> get_strings(const json& obj, const std::string& path, const char* key) {
  std::vector<std::string> out;
  auto it = obj.find(key);
  if (it == obj.end()) return out;
  const std::string p = path + "/" + key;
  if (!it->is_array()) fail(p, "expected an array of strings");
  for (size_t i = 0; i < it->size(); ++i) {
    out.push_back(get_string((*it)[i], p + "/" + std::to_string(i)));
  }
  return out;
}

}  // namespace

// What from_json and the built-in rows share: every check and normalisation after a
// category's fields are read, so both give the same table (and the same errors).
class CategoryTable::Builder {
 public:
  Builder() { table_.unknown_ = -1; }

  void add(Category c, const std::string& path) {
    for (const auto& [size, key] : {std::pair{&c.size_mean_m, "/size_mean_m/"}, std::pair{&c.size_std_m, "/size_std_m/"}})
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite((*size)[i]) || (*size)[i] <= 0.0)
          fail(path + key + std::to_string(i), "must be a positive finite number of metres");
    for (size_t k = 0; k < c.interactions.size(); ++k) {
      // A misspelt label would silently never match a person's action.
      const auto a = parse_action(c.interactions[k]);
      if (!a || !is_interaction(*a)) {
        fail(path + "/interactions/" + std::to_string(k),
             "\"" + c.interactions[k] + "\" is not an interaction label");
      }
    }
    if (!(c.seat_height_fraction > 0.0 && c.seat_height_fraction <= 1.0)) {
      fail(path + "/seat_height_fraction",
           "must be in (0, 1]: the seat's height above the box bottom over the box height");
    }
    // A name or alias meaning two categories would make find() depend on table order.
    std::vector<std::string> spellings = c.aliases;
    spellings.push_back(c.name);
    std::vector<std::string> folded(spellings.size());
    for (size_t k = 0; k < spellings.size(); ++k) {
      folded[k] = folded_name(spellings[k]);
      if (auto it = owner_.find(folded[k]); it != owner_.end())
        fail(path, "\"" + spellings[k] + "\" already names category \"" + table_.categories_[it->second].name + "\"");
    }
    const int index = static_cast<int>(table_.categories_.size());
    for (const std::string& f : folded) owner_.emplace(f, index);
    // find()'s order: each category's name (the last spelling), then its aliases.
    table_.spellings_.push_back({folded.back(), index});
    for (size_t k = 0; k + 1 < folded.size(); ++k) table_.spellings_.push_back({folded[k], index});
    double sum = 0.0;
    for (const auto& [parent, prob] : c.support_prior) {
      if (!std::isfinite(prob) || prob < 0.0) fail(path + "/support_prior/" + parent, "expected a probability");
      sum += prob;
    }
    // The script rounds to 6 decimals; renormalise so the documented sum-to-one holds
    // exactly, but refuse a table whose priors were edited into something else.
    if (!c.support_prior.empty()) {
      if (std::abs(sum - 1.0) > 1e-3) fail(path + "/support_prior", "probabilities sum to " + std::to_string(sum));
      for (auto& [parent, prob] : c.support_prior) prob /= sum;
    }
    // Most probable first, so readers (and the sampler) see the likely parents early.
    std::stable_sort(c.support_prior.begin(), c.support_prior.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    if (c.name == "unknown") table_.unknown_ = index;
    table_.categories_.push_back(std::move(c));
  }

  CategoryTable finish() {
    if (table_.categories_.empty()) fail("/categories", "expected a non-empty array");
    if (table_.unknown_ < 0) fail("/categories", "no category named \"unknown\"");
    // Parents are checked once the whole table is known.
    for (size_t i = 0; i < table_.categories_.size(); ++i) {
      for (const auto& [parent, prob] : table_.categories_[i].support_prior) {
        if (parent != "floor" && parent != "wall" && !table_.known(parent)) {
          fail("/categories/" + std::to_string(i) + "/support_prior/" + parent,
               "parent is not floor, wall or a category");
        }
      }
    }
    return std::move(table_);
  }

 private:
  CategoryTable table_;
  // Folded spelling -> category, to refuse a spelling that two categories share.
  std::unordered_map<std::string, int> owner_;
};

const CategoryTable& CategoryTable::builtin() {
  // From rows compiled into the library (cmake/embed/category_rows.cc): decoding the
  // table as a JSON document took 0.5 ms of every process's start.
  static const CategoryTable table = [] {
    Builder b;
    for (int i = 0; i < embedded::kCategoryRowCount; ++i) {
      const embedded::CategoryRow& r = embedded::kCategoryRows[i];
      Category c;
      c.name = r.name;
      c.size_mean_m = Vec3(r.size_mean_m[0], r.size_mean_m[1], r.size_mean_m[2]);
      c.size_std_m = Vec3(r.size_std_m[0], r.size_std_m[1], r.size_std_m[2]);
      c.container = r.container;
      c.small = r.small;
      c.seat_height_fraction = r.seat_height_fraction;
      c.interactions.assign(r.interactions, r.interactions + r.num_interactions);
      c.aliases.assign(r.aliases, r.aliases + r.num_aliases);
      for (int k = 0; k < r.num_support; ++k) c.support_prior.emplace_back(r.support[k].parent, r.support[k].probability);
      b.add(std::move(c), "/categories/" + std::to_string(i));
    }
    return b.finish();
  }();
  return table;
}

CategoryTable CategoryTable::from_json_text(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    fail("", std::string("not valid JSON: ") + e.what());
  }
  return from_json(doc);
}

CategoryTable CategoryTable::from_json(const nlohmann::json& doc) {
  if (!doc.is_object()) fail("", "expected a JSON object");
  const json& list = field(doc, "", "categories");
  if (!list.is_array() || list.empty()) fail("/categories", "expected a non-empty array");

  Builder b;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = "/categories/" + std::to_string(i);
    const json& e = list[i];
    if (!e.is_object()) fail(path, "expected an object");
    Category c;
    c.name = get_string(field(e, path, "name"), path + "/name");
    c.size_mean_m = get_size(field(e, path, "size_mean_m"), path + "/size_mean_m");
    c.size_std_m = get_size(field(e, path, "size_std_m"), path + "/size_std_m");
    if (e.contains("container")) c.container = get_bool(e["container"], path + "/container");
    if (e.contains("small")) c.small = get_bool(e["small"], path + "/small");
    c.interactions = get_strings(e, path, "interactions");
    c.aliases = get_strings(e, path, "aliases");
    if (auto it = e.find("seat_height_fraction"); it != e.end()) {
      if (!it->is_number()) fail(path + "/seat_height_fraction", "expected a number");
      c.seat_height_fraction = it->get<double>();
    }
    if (auto it = e.find("support_prior"); it != e.end()) {
      const std::string p = path + "/support_prior";
      if (!it->is_object()) fail(p, "expected an object of parent -> probability");
      for (const auto& [parent, value] : it->items()) {
        if (!value.is_number()) fail(p + "/" + parent, "expected a probability");
        c.support_prior.emplace_back(parent, value.get<double>());
      }
    }
    b.add(std::move(c), path);
  }
  return b.finish();
}

int CategoryTable::find(std::string_view name) const {
  // Against the folded spellings (same_name without folding the table's side each time:
  // building the table checks every support prior's parent, thousands of lookups).
  name = trim(name);
  for (const Spelling& sp : spellings_) {
    if (sp.folded.size() != name.size()) continue;
    size_t i = 0;
    while (i < name.size() && fold(name[i]) == sp.folded[i]) ++i;
    if (i == name.size()) return sp.category;
  }
  return unknown_;
}

bool CategoryTable::known(std::string_view name) const {
  const int i = find(name);
  return i != unknown_ || same_name(name, categories_[unknown_].name);
}

double CategoryTable::support_probability(int child, std::string_view parent) const {
  constexpr double kUnlisted = 1e-3;
  if (child < 0 || child >= size()) return kUnlisted;
  const auto& prior = categories_[child].support_prior;
  // Exact names first: the sampler passes canonical names, so this is the hot path.
  for (const auto& [name, prob] : prior) {
    if (name == parent) return prob;
  }
  // Then any spelling the table knows ("Night Stand", an alias).
  std::string_view canonical = parent;
  if (parent != "floor" && parent != "wall") {
    if (same_name(parent, "floor")) {
      canonical = "floor";
    } else if (same_name(parent, "wall")) {
      canonical = "wall";
    } else if (known(parent)) {
      canonical = categories_[find(parent)].name;
    }
  }
  if (canonical != parent) {
    for (const auto& [name, prob] : prior) {
      if (name == canonical) return prob;
    }
  }
  return kUnlisted;
}

bool CategoryTable::takes_part_in(int category, std::string_view action) const {
  if (category < 0 || category >= size()) return false;
  const auto& acts = categories_[category].interactions;
  return std::find(acts.begin(), acts.end(), action) != acts.end();
}

}  // namespace holistic
