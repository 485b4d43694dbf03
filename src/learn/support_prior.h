// The support prior p(supporter | category) of data/categories.json, derived from SUN
// RGB-D support counts (../shared/data/priors/support_relation.json: object ->
// {supporter -> count}, from the original Holistic++ code). Formerly
// scripts/derive-support-prior (retired: this reproduces its numbers exactly).
//
// Per category:
//  1. Children: every counted object whose name is the category's name or one of its
//     aliases (lower case; ' ', '_' and '-' alike). "unknown" takes every counted object.
//  2. Supporters mapped the same way; "floor" and "wall" kept; supporters with no
//     category (carpet, stove) dropped and counted: a parent must be something a scene
//     holds.
//  3. p = (count + 1) / (total + K) over the K parents that appear (add-one), rounded to
//     6 decimals; most probable first, ties by name.
//  4. No counts at all: a marked fallback (small: table 0.45, desk 0.45, floor 0.1;
//     others: floor 0.9, wall 0.1).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace holistic {

struct SupportCategory {
  std::string name;
  std::vector<std::string> aliases;
  bool small = false;
};

struct DerivedSupport {
  std::vector<std::pair<std::string, double>> prior;  // ordered as written
  nlohmann::ordered_json from;                        // the table's "support_prior_from"
};

// The lower-cased name with ' ', '_', '-' as '_' and surrounding whitespace removed.
std::string normalise_category_name(const std::string& name);

// One result per category, in order. `counts` is the parsed support_relation.json.
// Throws std::runtime_error when a name or alias names two categories, or the counts
// are not object -> {name -> non-negative integer}.
std::vector<DerivedSupport> derive_support_priors(const std::vector<SupportCategory>& categories,
                                                  const nlohmann::json& counts);

}  // namespace holistic
