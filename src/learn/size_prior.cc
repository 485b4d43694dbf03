#include "learn/size_prior.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "learn/json_layout.h"

namespace holistic {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& why) {
  throw std::runtime_error(file + ": " + path + ": " + why);
}

std::vector<double> numbers(const nlohmann::json& v, size_t n, const std::string& file, const std::string& path) {
  if (!v.is_array() || v.size() != n) fail(file, path, "expected " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    if (!v[i].is_number() || !(v[i].get<double>() > 0)) fail(file, path + "/" + std::to_string(i), "expected a positive number");
    out.push_back(v[i].get<double>());
  }
  return out;
}

const nlohmann::json& member(const nlohmann::json& o, const char* key, const std::string& file, const std::string& path) {
  if (!o.is_object() || !o.contains(key)) fail(file, path + "/" + key, "missing");
  return o[key];
}

nlohmann::ordered_json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

SizePriors derive_size_priors(const nlohmann::json& published, const nlohmann::json& hand,
                              const std::vector<std::string>& categories) {
  const std::string pub_file = "sources/sunrgbd_sizes.json", hand_file = "sources/hand_priors.json";
  struct Published {
    std::string cls;
    Vec3 median_xyz;
    double height_mean, height_std;
  };
  std::map<std::string, Published> pub;
  const nlohmann::json& classes = member(published, "classes", pub_file, "");
  if (!classes.is_array() || classes.empty()) fail(pub_file, "/classes", "expected a non-empty array");
  for (size_t i = 0; i < classes.size(); ++i) {
    const std::string p = "/classes/" + std::to_string(i);
    const nlohmann::json& e = classes[i];
    const std::string cat = member(e, "category", pub_file, p).get<std::string>();
    const auto lwh = numbers(member(member(e, "votenet_median", pub_file, p), "lwh_m", pub_file, p + "/votenet_median"),
                             3, pub_file, p + "/votenet_median/lwh_m");
    const auto h = numbers(member(member(e, "copy_paste_height", pub_file, p), "half_mean_std_m", pub_file,
                                  p + "/copy_paste_height"),
                           2, pub_file, p + "/copy_paste_height/half_mean_std_m");
    if (pub.count(cat)) fail(pub_file, p + "/category", "\"" + cat + "\" has a second entry");
    // l runs along the heading (front to back: the table's depth), w across it.
    pub[cat] = {member(e, "class", pub_file, p).get<std::string>(), Vec3(lwh[1], lwh[0], lwh[2]), 2 * h[0], 2 * h[1]};
  }

  SizePriors out;
  double sum_rel = 0;
  for (const auto& [cat, p] : pub) sum_rel += p.height_std / p.height_mean;
  out.published_classes = static_cast<int>(pub.size());
  out.xy_relative_std = sum_rel / static_cast<double>(pub.size());
  const double rel = out.xy_relative_std;

  for (const auto& [cat, p] : pub) {
    SizePrior s;
    s.mean_m = Vec3(round_to(p.median_xyz.x(), 3), round_to(p.median_xyz.y(), 3), round_to(p.height_mean, 3));
    s.std_m = Vec3(round_to(rel * p.median_xyz.x(), 3), round_to(rel * p.median_xyz.y(), 3), round_to(p.height_std, 3));
    s.from["method"] = "published";
    s.from["sunrgbd_class"] = p.cls;
    s.from["mean"] = "x, y: VoteNet medians of w, l; z: 3D Copy-Paste mean height";
    s.from["std"] = "z: 3D Copy-Paste; x, y: estimated, " + fixed_text(rel, 3) + " x mean";
    out.by_category[cat] = s;
  }

  const nlohmann::json& sizes = member(hand, "sizes", hand_file, "");
  if (!sizes.is_array()) fail(hand_file, "/sizes", "expected an array");
  for (size_t i = 0; i < sizes.size(); ++i) {
    const std::string p = "/sizes/" + std::to_string(i);
    const nlohmann::json& e = sizes[i];
    const std::string cat = member(e, "category", hand_file, p).get<std::string>();
    if (out.by_category.count(cat))
      fail(hand_file, p + "/category", "\"" + cat + "\" already has " + (pub.count(cat) ? "published" : "hand") + " sizes");
    const auto m = numbers(member(e, "size_mean_m", hand_file, p), 3, hand_file, p + "/size_mean_m");
    const auto sd = numbers(member(e, "size_std_m", hand_file, p), 3, hand_file, p + "/size_std_m");
    SizePrior s;
    nlohmann::ordered_json widened = nlohmann::ordered_json::array();
    for (int k = 0; k < 3; ++k) {
      s.mean_m[k] = round_to(m[k], 3);
      const double floor = rel * m[k];
      s.std_m[k] = round_to(std::max(sd[k], floor), 3);
      if (sd[k] < floor) widened.push_back(std::string(1, "xyz"[k]));
    }
    s.from["method"] = "hand";
    s.from["reason"] = "no published SUN RGB-D statistics";
    s.from["hand_std_m"] = vec_json(Vec3(sd[0], sd[1], sd[2]));
    s.from["widened"] = widened;
    out.by_category[cat] = s;
  }

  for (const std::string& c : categories)
    if (!out.by_category.count(c))
      throw std::runtime_error("category \"" + c + "\" has no size source: neither " + pub_file + " nor " + hand_file +
                               " names it");
  for (const auto& [cat, s] : out.by_category)
    if (std::find(categories.begin(), categories.end(), cat) == categories.end())
      throw std::runtime_error("size sources name \"" + cat + "\", which is not a category of the table");
  return out;
}

}  // namespace holistic
