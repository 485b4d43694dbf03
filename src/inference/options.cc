#include "inference/options.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "scene/io.h"

namespace holistic {
namespace {

// Visits every numeric option with its JSON name, so validation, reading and writing
// share one list.
template <typename Options, typename Fn>
void visit_numbers(Options& o, Fn&& fn) {
  fn("weights.support", o.weights.support);
  fn("weights.collision", o.weights.collision);
  fn("weights.hoi", o.weights.hoi);
  fn("weights.objects_2d", o.weights.objects_2d);
  fn("weights.humans_2d", o.weights.humans_2d);
  fn("weights.prior", o.weights.prior);
  fn("weights.evidence", o.weights.evidence);
  fn("evidence.object_x_m", o.evidence.object_x_m);
  fn("evidence.object_y_m", o.evidence.object_y_m);
  fn("evidence.object_z_m", o.evidence.object_z_m);
  fn("evidence.object_size_log", o.evidence.object_size_log);
  fn("evidence.human_x_m", o.evidence.human_x_m);
  fn("evidence.human_y_m", o.evidence.human_y_m);
  fn("evidence.human_z_m", o.evidence.human_z_m);
  fn("evidence.camera_angle_rad", o.evidence.camera_angle_rad);
  fn("evidence.camera_height_m", o.evidence.camera_height_m);
  for (auto [name, p] : {std::pair{"phase1", &o.phase1}, std::pair{"phase3", &o.phase3},
                         std::pair{"phase4", &o.phase4}}) {
    fn(std::string(name) + ".t_start", p->t_start);
    fn(std::string(name) + ".t_end", p->t_end);
  }
  fn("steps.object_translate_m", o.steps.object_translate_m);
  fn("steps.object_rotate_rad", o.steps.object_rotate_rad);
  fn("steps.object_scale_log", o.steps.object_scale_log);
  fn("steps.human_translate_m", o.steps.human_translate_m);
  fn("steps.human_rotate_rad", o.steps.human_rotate_rad);
  fn("steps.human_scale_log", o.steps.human_scale_log);
  fn("steps.wall_m", o.steps.wall_m);
  fn("steps.floor_m", o.steps.floor_m);
  fn("steps.camera_rad", o.steps.camera_rad);
  fn("steps.min_step_fraction", o.steps.min_step_fraction);
  fn("downhill_probability", o.downhill_probability);
  fn("layout_move_probability", o.layout_move_probability);
  fn("camera_move_probability", o.camera_move_probability);
  fn("support_lambda", o.support_lambda);
  fn("max_slide_factor", o.max_slide_factor);
  fn("contact_max_image_cost", o.contact_max_image_cost);
  fn("support_none_score", o.support_none_score);
  fn("support_prior_lift", o.support_prior_lift);
  fn("hoi_action_threshold", o.hoi_action_threshold);
  fn("hoi_match_radius_m", o.hoi_match_radius_m);
  fn("scene_scale_probability", o.scene_scale_probability);
  fn("layout_wall_std_m", o.layout_wall_std_m);
  fn("tilt_move_fraction", o.tilt_move_fraction);
  fn("yaw_init_std_rad", o.yaw_init_std_rad);
  fn("size_prior_nu", o.size_prior_nu);
  fn("steps.scene_scale_log", o.steps.scene_scale_log);
  fn("steps.slide_log", o.steps.slide_log);
  fn("top_down_threshold", o.top_down_threshold);
  fn("hoi_outlier_nats", o.hoi_outlier_nats);
  fn("human_collision_fraction", o.human_collision_fraction);
}

template <typename Options, typename Fn>
void visit_ints(Options& o, Fn&& fn) {
  fn("phase1.iterations", o.phase1.iterations);
  fn("phase3.iterations", o.phase3.iterations);
  fn("phase4.iterations", o.phase4.iterations);
  fn("support_reselect_every", o.support_reselect_every);
}

// "phase1.iterations" -> "/phase1/iterations", the option's place in a --config file.
std::string pointer_name(const std::string& name) {
  std::string pointer = "/" + name;
  for (auto& ch : pointer)
    if (ch == '.') ch = '/';
  return pointer;
}

}  // namespace

bool InferOptions::validate(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  bool ok = true;
  std::string why;
  visit_numbers(*this, [&](const std::string& name, double v) {
    if (ok && (!std::isfinite(v) || v < 0)) {
      ok = false;
      why = pointer_name(name) + ": must be a finite number >= 0 (got " + std::to_string(v) + ")";
    }
  });
  if (!ok) return fail(why);
  visit_ints(*this, [&](const std::string& name, int v) {
    if (ok && (v < 0 || v > kMaxIterations)) {
      ok = false;
      why = pointer_name(name) + ": must be in [0, " + std::to_string(kMaxIterations) + "] (got " +
            std::to_string(v) + ")";
    }
  });
  if (!ok) return fail(why);
  for (const PhaseSchedule* p : {&phase1, &phase3, &phase4})
    if (p->iterations > 0 && (p->t_start <= 0 || p->t_end <= 0 || p->t_end > p->t_start))
      return fail("phase temperatures need 0 < t_end <= t_start");
  if (downhill_probability <= 0.5 || downhill_probability >= 1)
    return fail("downhill_probability must be in (0.5, 1)");
  if (layout_move_probability + camera_move_probability + scene_scale_probability >= 1)
    return fail("layout, camera and scene-scale move probabilities must sum below 1");
  if (hoi_action_threshold > 1 || top_down_threshold > 1)
    return fail("action thresholds are probabilities in [0, 1]");
  if (tilt_move_fraction > 1) return fail("tilt_move_fraction must be in [0, 1]");
  if (max_slide_factor < 1) return fail("max_slide_factor must be >= 1");
  if (steps.min_step_fraction > 1) return fail("steps.min_step_fraction must be in [0, 1]");
  return true;
}

namespace {

std::string number_text(const nlohmann::json& v) { return v.dump(); }

// A whole number in [0, max]: integers as written, or a float with no fraction (10.0 as
// some writers emit it). Checked before converting, as a float beyond the target's
// range has no defined conversion.
template <typename Fail>
long long whole_count(const nlohmann::json& v, long long max, const std::string& pointer, Fail&& fail) {
  if (!v.is_number()) fail(pointer, "must be a whole number, got " + number_text(v));
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(max))
      fail(pointer, "must be at most " + std::to_string(max) + ", got " + number_text(v));
    return static_cast<long long>(v.get<std::uint64_t>());
  }
  if (v.is_number_integer()) {
    const long long x = v.get<long long>();
    if (x < 0) fail(pointer, "must be >= 0, got " + number_text(v));
    if (x > max) fail(pointer, "must be at most " + std::to_string(max) + ", got " + number_text(v));
    return x;
  }
  const double x = v.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) fail(pointer, "must be a whole number, got " + number_text(v));
  if (x < 0) fail(pointer, "must be >= 0, got " + number_text(v));
  if (x > static_cast<double>(max))
    fail(pointer, "must be at most " + std::to_string(max) + ", got " + number_text(v));
  return static_cast<long long>(x);
}

// The seed: any unsigned 64-bit integer (a float only when it is whole and below 2^64).
template <typename Fail>
std::uint64_t seed_value(const nlohmann::json& v, Fail&& fail) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && x >= 0 && x < 18446744073709551616.0)
      return static_cast<std::uint64_t>(x);
  }
  fail("/seed", "must be an unsigned integer, got " + v.dump());
  return 0;
}

}  // namespace

template <typename Fail>
void InferOptions::apply_json(const nlohmann::json& config, Fail&& fail) {
  if (!config.is_object()) fail("", "the config must be a JSON object");
  nlohmann::json flat = config.flatten();
  // flatten() writes an empty object as a null leaf: an empty group sets nothing.
  for (auto it = flat.begin(); it != flat.end();) {
    const nlohmann::json::json_pointer ptr(it.key());
    if (it->is_null() && config.contains(ptr) && config.at(ptr).is_object()) it = flat.erase(it);
    else ++it;
  }
  visit_numbers(*this, [&](const std::string& name, double& field) {
    const std::string pointer = pointer_name(name);
    auto it = flat.find(pointer);
    if (it == flat.end()) return;
    if (!it->is_number()) fail(pointer, "must be a number");
    field = it->get<double>();
    flat.erase(it);
  });
  visit_ints(*this, [&](const std::string& name, int& field) {
    const std::string pointer = pointer_name(name);
    auto it = flat.find(pointer);
    if (it == flat.end()) return;
    field = static_cast<int>(whole_count(*it, kMaxIterations, pointer, fail));
    flat.erase(it);
  });
  for (const char* name : {"/seed", "/use_hoi", "/use_physics", "/record_trace", "/objects_2d_hull", "/rest_on_supports"}) {
    auto it = flat.find(name);
    if (it == flat.end()) continue;
    const std::string key = std::string(name).substr(1);
    if (key == "seed") {
      seed = seed_value(*it, fail);
    } else {
      if (!it->is_boolean()) fail(name, "must be true or false");
      (key == "use_hoi"       ? use_hoi
       : key == "use_physics" ? use_physics
       : key == "record_trace" ? record_trace
       : key == "rest_on_supports" ? rest_on_supports
                              : objects_2d_hull) = it->get<bool>();
    }
    flat.erase(it);
  }
  if (!flat.empty()) fail(flat.begin().key(), "unknown option");
}

void InferOptions::update_from_json(const nlohmann::json& config) {
  apply_json(config, [](const std::string& pointer, const std::string& reason) {
    throw std::runtime_error((pointer.empty() ? std::string("/") : pointer) + ": " + reason);
  });
}

void InferOptions::update_from_config_text(const std::string& text, const std::string& file) {
  apply_json(parse_json_document(text, file), [&](const std::string& pointer, const std::string& reason) {
    throw InputError(file, pointer, reason);
  });
}

void InferOptions::update_from_config_file(const std::string& path) {
  apply_json(parse_json_document_file(path), [&](const std::string& pointer, const std::string& reason) {
    throw InputError(path, pointer, reason);
  });
}

nlohmann::json InferOptions::to_json() const {
  nlohmann::json flat;
  auto put = [&](const std::string& name, auto v) {
    std::string pointer = "/" + name;
    for (auto& ch : pointer)
      if (ch == '.') ch = '/';
    flat[pointer] = v;
  };
  visit_numbers(*this, put);
  visit_ints(*this, put);
  flat["/seed"] = seed;
  flat["/use_hoi"] = use_hoi;
  flat["/use_physics"] = use_physics;
  flat["/record_trace"] = record_trace;
  flat["/objects_2d_hull"] = objects_2d_hull;
  flat["/rest_on_supports"] = rest_on_supports;
  return flat.unflatten();
}

}  // namespace holistic
