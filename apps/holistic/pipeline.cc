#include "pipeline.h"

#include <fstream>

#include "inference/convert.h"

#ifndef HOLISTIC_VERSION
#define HOLISTIC_VERSION "0.0.0"
#endif

namespace holistic::cli {

bool make_infer_options(const PipelineFlags& f, bool as_run, InferOptions* o, std::string* why) {
  if (!f.config.empty()) {
    try {
      o->update_from_config_file(f.config);
    } catch (const InputError& e) {
      *why = e.what();
      return false;
    }
  }
  if (f.seed_given || (as_run && f.config.empty())) o->seed = f.seed;
  if (f.no_hoi) o->use_hoi = false;
  if (f.no_physics) o->use_physics = false;
  if (!o->validate(why)) {
    *why = (f.config.empty() ? std::string("options") : f.config) + ": " + *why;
    return false;
  }
  return true;
}

InferResult infer_file(const std::string& input, const InferOptions& options) {
  const Scene scene = read_scene_file(input);
  InferResult result;
  try {
    result = infer(scene, options);
  } catch (const SceneNotReady& e) {
    throw InputError(input, "", e.what());
  }
  result.scene.meta["tool"] = "holistic " HOLISTIC_VERSION;
  return result;
}

RunResult run_file(const std::string& input, const std::string& output, ImportArgs* import,
                   const SceneInitOptions& init_options, const InferOptions& infer_options,
                   ImportReport* imported) {
  const Scene obs = load_observations(input, import, output, imported);
  RunResult result = init_and_infer(obs, init_options, infer_options);
  result.scene.meta["tool"] = "holistic " HOLISTIC_VERSION;
  result.initial.meta["tool"] = "holistic " HOLISTIC_VERSION;
  return result;
}

}  // namespace holistic::cli
