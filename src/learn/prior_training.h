// `holistic train priors`: the shipped prior tables reproduced from real data.
//   data/categories.json: size_mean_m / size_std_m (learn/size_prior.h, from published
//     SUN RGB-D statistics in data/sources/), seat_height_fraction (learn/sit_prior.h,
//     from i3DB's furniture), support_prior (learn/support_prior.h, from
//     ../shared/data/priors/support_relation.json); every other field (names, aliases,
//     flags, interactions, notes) is hand-written and kept as it is.
//   data/hoi_priors.json: the sit entry's mean and covariance from i3DB's sitting frames,
//     the people's stature from i3DB's skeletons (learn/stature_prior.h); the other
//     actions have no real 3D data here and keep their hand-set figures.
// The same inputs give the same bytes (no dates, fixed order, rounded figures).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "learn/sit_prior.h"
#include "learn/size_prior.h"
#include "learn/stature_prior.h"

namespace holistic {

struct PriorTrainingOptions {
  std::string data_dir = "../shared/data";  // priors/, i3db/, sunrgbd-samples/
  // The current tables (their hand-written fields) and sources/ (published and hand-set
  // figures): the repository's data/ folder.
  std::string tables_dir = "data";
  SitPriorOptions sit;
  bool validate(std::string* error) const;
};

// How a table's sizes score real boxes: per object 0.5 sum_k ((s_k - mean_k) / std_k)^2
// (energy/prior.h, the better of the two width/depth assignments).
struct SampleSizeScore {
  std::string file, label, category;
  Vec3 size_m = Vec3::Zero();  // x = 2 w, y = 2 l, z = 2 h of the label line
  double energy = 0;
};

struct PriorTrainingResult {
  std::string categories_text;   // data/categories.json
  std::string hoi_priors_text;   // data/hoi_priors.json
  SizePriors sizes;
  SitMeasurement sit;
  StatureMeasurement stature;
  std::vector<std::string> recordings;
};

// Throws std::runtime_error naming the file (and JSON path) on missing or malformed input.
PriorTrainingResult train_priors(const PriorTrainingOptions& options);

// The SUN RGB-D label files in `label_dir` (votenet format) scored under `categories_json`
// (the text of a category table).
std::vector<SampleSizeScore> score_sunrgbd_sizes(const std::string& label_dir, const std::string& categories_json);

}  // namespace holistic
