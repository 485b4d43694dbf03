// What `holistic infer` and `holistic run` do to one input, shared with `holistic batch`
// so that a batch's result is the single command's, byte for byte.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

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

// `holistic infer INPUT`: the document read, inferred, stamped with the tool's version.
// Throws InputError (bad document) and SceneNotReady (nothing to infer from).
InferResult infer_file(const std::string& input, const InferOptions& options);

// `holistic run INPUT -o OUTPUT` (OUTPUT: where image.path will be relative to): the
// observations loaded (a document, a Total3D folder, an adapter's file), init, infer,
// stamped. Throws InputError.
RunResult run_file(const std::string& input, const std::string& output, ImportArgs* import,
                   const SceneInitOptions& init_options, const InferOptions& infer_options,
                   ImportReport* imported);

}  // namespace holistic::cli
