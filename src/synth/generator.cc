#include "synth/generator.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include "scene/io.h"
#include "synth/builder.h"
#include "synth/room.h"

namespace holistic {
namespace {

bool check(std::initializer_list<std::pair<const char*, double>> values, double hi, std::string* error) {
  for (const auto& [name, v] : values) {
    if (!std::isfinite(v) || v < 0 || v > hi) {
      if (error) {
        std::ostringstream m;
        m << name << " must be a finite number in [0, " << hi << "] (got " << v << ")";
        *error = m.str();
      }
      return false;
    }
  }
  return true;
}

}  // namespace

bool DetectionNoise::validate(std::string* error) const {
  if (!check({{"box_jitter", box_jitter}, {"keypoint_px", keypoint_px}, {"small_px", small_px},
              {"large_px", large_px}, {"false_positives", false_positives}},
             1e4, error))
    return false;
  if (!check({{"miss_large", miss_large}, {"miss_small", miss_small}, {"keypoint_missing", keypoint_missing},
              {"action_noise", action_noise}, {"min_visible_fraction", min_visible_fraction}},
             1.0, error))
    return false;
  const char* why = false_positives > 20 ? "false_positives must be at most 20 per scene"
                    : small_px >= large_px ? "small_px must be less than large_px"
                                           : nullptr;
  if (why && error) *error = why;
  return why == nullptr;
}

bool InitNoise::validate(std::string* error) const {
  return check({{"object_translate_m", object_translate_m}, {"object_depth_m", object_depth_m},
                {"object_yaw_rad", object_yaw_rad}, {"object_scale_log", object_scale_log},
                {"human_translate_m", human_translate_m}, {"human_depth_m", human_depth_m},
                {"human_yaw_rad", human_yaw_rad}, {"human_scale_log", human_scale_log}, {"joint_m", joint_m},
                {"camera_height_m", camera_height_m}, {"camera_angle_rad", camera_angle_rad},
                {"wall_m", wall_m}, {"layout_yaw_rad", layout_yaw_rad}},
               10.0, error);
}

const char* synth_world_name(SynthWorld world) {
  switch (world) {
    case SynthWorld::kModelPriors:
      return "model-priors";
    case SynthWorld::kShifted:
      return "shifted";
  }
  return "unknown";
}

bool parse_synth_world(const std::string& name, SynthWorld* world) {
  for (SynthWorld w : {SynthWorld::kModelPriors, SynthWorld::kShifted})
    if (name == synth_world_name(w)) {
      *world = w;
      return true;
    }
  return false;
}

bool SynthOptions::validate(std::string* error) const {
  auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (world != SynthWorld::kModelPriors && world != SynthWorld::kShifted)
    return fail("world must be model-priors or shifted");
  if (min_humans < 0 || max_humans < min_humans || max_humans > 6)
    return fail("people per scene need 0 <= min_humans <= max_humans <= 6");
  if (!(min_visible > 0 && min_visible <= 1)) return fail("min_visible must be in (0, 1]");
  if (!(hoi_spread >= 0 && hoi_spread <= 2)) return fail("hoi_spread must be in [0, 2]");
  return detection.validate(error) && init.validate(error);
}

SynthScene generate_scene(const SynthOptions& options, int index) {
  std::string why;
  if (!options.validate(&why)) throw std::invalid_argument(why);
  SynthScene out;
  out.seed = options.seed + static_cast<std::uint64_t>(index);
  char name[32];
  std::snprintf(name, sizeof name, "scene_%06llu", static_cast<unsigned long long>(out.seed));
  out.name = name;
  // A room too cramped for its people is drawn again (from a derived seed, so the
  // result still depends on the seed alone).
  Scene truth;
  for (std::uint64_t attempt = 0;; ++attempt) {
    synth_detail::RoomBuilder builder(options, out.seed * 0x2545f4914f6cdd1dULL + attempt);
    builder.make_room();
    builder.furnish();
    builder.add_people();
    truth = builder.scene();
    const bool enough = static_cast<int>(truth.humans.size()) >= std::min(options.min_humans, 1) &&
                        truth.objects.size() >= 2;
    if (enough || attempt >= 50) break;
  }
  project_observations(&truth);
  for (SceneObject& o : truth.objects) o.score = 1.0;
  nlohmann::json meta = {{"generator", "holistic synth"}, {"seed", out.seed}};
  // Only a shifted scene says so: the published scenes stay byte for byte as they were.
  if (options.world != SynthWorld::kModelPriors) meta["world"] = synth_world_name(options.world);
  truth.meta = meta;
  synth_detail::make_observations(truth, options, out.seed, &out.observations, &out.initial);
  out.observations.meta = meta;
  out.initial.meta = meta;
  // Each scene as its file reads back: a document stores world joints only, so a person's
  // scale and yaw come back re-derived (HumanPose::from_joints), and inference started
  // from memory must see what `holistic infer` sees from the file.
  out.truth_text = scene_to_text(truth);
  out.observations_text = scene_to_text(out.observations);
  out.initial_text = scene_to_text(out.initial);
  out.truth = parse_scene_text(out.truth_text, out.name + "/gt.json");
  out.observations = parse_scene_text(out.observations_text, out.name + "/obs.json");
  out.initial = parse_scene_text(out.initial_text, out.name + "/init.json");
  return out;
}

void write_synth_scene(const std::string& dir, const SynthScene& scene) {
  const std::filesystem::path folder = std::filesystem::path(dir) / scene.name;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": cannot create the folder: " + ec.message());
  write_text_atomic((folder / "obs.json").string(), scene.observations_text);
  write_text_atomic((folder / "init.json").string(), scene.initial_text);
  write_text_atomic((folder / "gt.json").string(), scene.truth_text);
}

}  // namespace holistic
