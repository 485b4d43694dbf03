// What `holistic infer` and `holistic run` do to one input, shared with `holistic batch`
// so that a batch's result is the single command's, byte for byte.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "batch/batch.h"
#include "import_cli.h"
#include "inference/infer.h"
#include "init/scene_init.h"

namespace holistic::cli {

// Inference options as the commands build them: the --config file, then the flags.
// For infer the seed replaces the config's only when given; run (as_run) also uses it
// when there is no config. False with the reason (naming the config file).
struct PipelineFlags {
  std::string config;
  std::uint64_t seed = 1;
  bool seed_given = false;
  bool no_hoi = false, no_physics = false;
};
bool make_infer_options(const PipelineFlags& flags, bool as_run, InferOptions* options, std::string* why);
// The same with the config already read (nullptr: none; flags.config is not looked at),
// named `config_name` in the reasons. The Python binding passes its options dict here.
bool make_infer_options(const nlohmann::json* config, const std::string& config_name, const PipelineFlags& flags,
                        bool as_run, InferOptions* options, std::string* why);

// `holistic infer INPUT`: the document read, inferred, stamped with the tool's version.
// Throws InputError (bad document) and SceneNotReady (nothing to infer from).
InferResult infer_file(const std::string& input, const InferOptions& options);

// The image cues init takes (init/scene_init.h ImageCues): the line segments of the
// observations' image (image.path, relative to the folder of `output`), detected by the
// image module, when `mode` is "on", or "auto" and the image file exists. Throws
// InputError when "on" and the image cannot be read.
ImageCues image_cues(const Scene& observations, const std::string& output, const std::string& mode);

// `holistic run INPUT -o OUTPUT` (OUTPUT: where image.path will be relative to): the
// observations loaded (a document, a Total3D folder, an adapter's file), init, infer,
// stamped. Throws InputError.
RunResult run_file(const std::string& input, const std::string& output, ImportArgs* import,
                   const SceneInitOptions& init_options, const InferOptions& infer_options,
                   ImportReport* imported);

// `holistic init`'s known camera values (--pitch, --roll in degrees, --height in metres
// above the floor, --no-refine-camera; NaN: not given), put into the observations as if
// the document had them. False with the reason.
struct InitCameraArgs {
  double pitch_deg = NAN, roll_deg = NAN, height_m = NAN;
  bool no_refine = false;
};
bool apply_camera_args(const InitCameraArgs& args, Scene* observations, SceneInitOptions* options, std::string* why);

// One input of `holistic batch` (without --render): the result's text in `document`
// (not yet written), or the failure. as_run: the run route (`holistic run INPUT`), else
// infer (a Total3D folder is refused). Used by the batch command and the Python binding's
// Dask runner, so that both write what the single command writes.
BatchJobResult batch_document(const BatchInput& input, const std::string& output, bool as_run,
                              const ImportArgs& import, const SceneInitOptions& init_options,
                              const InferOptions& infer_options);

// `holistic validate`'s line for a document that read cleanly: "<label>: valid
// holistic-scene/1: N objects (...), M humans (...), layout ..., relations".
// What a document holds, as `holistic validate` counts it.
struct SceneCounts {
  int objects_with_box3d = 0, objects_with_bbox2d = 0, humans_with_joints3d = 0, humans_with_keypoints2d = 0;
};
SceneCounts count_contents(const Scene& scene);
std::string validate_summary(const std::string& label, const Scene& scene);

// "holistic <version>", the stamp of meta.tool.
const char* tool_stamp();

}  // namespace holistic::cli
