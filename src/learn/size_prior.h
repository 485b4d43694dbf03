// Size priors of data/categories.json (size_mean_m, size_std_m: full extents in metres,
// x width, y depth, z height) from published SUN RGB-D statistics
// (data/sources/sunrgbd_sizes.json) and, for categories without any, the hand-set
// figures of data/sources/hand_priors.json. docs/priors.md gives the reasoning.
//
// Published classes: x, y = VoteNet's medians of w and l; z mean and std = 3D Copy-Paste's
// mean and standard deviation of the height. Neither source gives a spread of width or
// depth: those are `xy_relative_std` x the mean, where xy_relative_std is the mean over
// the published classes of std/mean of the height.
// Hand classes: the hand mean; each spread at least xy_relative_std x the mean, so that
// no hand-set prior is narrower, relative to its size, than the typical published one.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/types.h"

namespace holistic {

struct SizePrior {
  Vec3 mean_m = Vec3::Zero();
  Vec3 std_m = Vec3::Zero();
  nlohmann::ordered_json from;  // the table's "size_from"
};

struct SizePriors {
  std::map<std::string, SizePrior> by_category;
  double xy_relative_std = 0;  // the estimate above
  int published_classes = 0;
};

// Figures rounded to millimetres. Throws std::runtime_error naming the file and the
// JSON path on malformed sources, a category with two sources, or one of `categories`
// with none.
SizePriors derive_size_priors(const nlohmann::json& published, const nlohmann::json& hand,
                              const std::vector<std::string>& categories);

}  // namespace holistic
