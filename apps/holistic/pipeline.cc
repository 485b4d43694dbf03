#include "pipeline.h"

#include <filesystem>
#include <fstream>

#include "image_module.h"
#include "inference/convert.h"
#include "scene/io.h"

#ifndef HOLISTIC_VERSION
#define HOLISTIC_VERSION "0.0.0"
#endif

namespace holistic::cli {

bool make_infer_options(const PipelineFlags& f, bool as_run, InferOptions* o, std::string* why) {
  if (f.config.empty()) return make_infer_options(nullptr, "", f, as_run, o, why);
  // Configs are read as scene documents are: depth, size and duplicate keys checked.
  nlohmann::json config;
  try {
    config = parse_json_document_file(f.config);
  } catch (const InputError& e) {
    *why = e.what();
    return false;
  }
  return make_infer_options(&config, f.config, f, as_run, o, why);
}

bool make_infer_options(const nlohmann::json* config, const std::string& config_name, const PipelineFlags& f,
                        bool as_run, InferOptions* o, std::string* why) {
  if (config) {
    try {
      o->update_from_json(*config);
    } catch (const std::runtime_error& e) {
      *why = config_name + ": " + e.what();
      return false;
    }
  }
  if (f.seed_given || (as_run && !config)) o->seed = f.seed;
  if (f.no_hoi) o->use_hoi = false;
  if (f.no_physics) o->use_physics = false;
  if (!o->validate(why)) {
    *why = (config ? config_name : std::string("options")) + ": " + *why;
    return false;
  }
  return true;
}

bool apply_camera_args(const InitCameraArgs& a, Scene* s, SceneInitOptions* o, std::string* why) {
  if (std::isfinite(a.pitch_deg) || std::isfinite(a.roll_deg)) {
    if (!std::isfinite(a.pitch_deg) || !std::isfinite(a.roll_deg)) {
      *why = "--pitch and --roll go together (give both; 0 for a level camera)";
      return false;
    }
    s->camera.cam_from_world = cam_from_world_from_pitch_roll(a.pitch_deg * M_PI / 180, a.roll_deg * M_PI / 180);
    s->has_rotation = true;
  }
  if (std::isfinite(a.height_m)) {
    if (!(a.height_m > 0)) {
      *why = "--height must be positive (metres above the floor)";
      return false;
    }
    o->camera.known_height_m = a.height_m;
  }
  if (a.no_refine) o->camera.refine_with_objects = false;
  return true;
}

SceneCounts count_contents(const Scene& s) {
  SceneCounts c;
  for (const auto& o : s.objects) {
    c.objects_with_box3d += o.box3d.has_value();
    c.objects_with_bbox2d += o.bbox2d.has_value();
  }
  for (const auto& h : s.humans) {
    c.humans_with_joints3d += h.pose.has_value();
    c.humans_with_keypoints2d += h.keypoint_layout.has_value();
  }
  return c;
}

std::string validate_summary(const std::string& label, const Scene& s) {
  const SceneCounts c = count_contents(s);
  const int with_box = c.objects_with_box3d, with_bbox = c.objects_with_bbox2d;
  const int with_pose = c.humans_with_joints3d, with_kp = c.humans_with_keypoints2d;
  return label + ": valid holistic-scene/1: " + std::to_string(s.objects.size()) + " objects (" +
         std::to_string(with_bbox) + " with bbox2d, " + std::to_string(with_box) + " with box3d), " +
         std::to_string(s.humans.size()) + " humans (" + std::to_string(with_kp) + " with keypoints2d, " +
         std::to_string(with_pose) + " with joints3d), layout " + (s.layout ? "present" : "absent") + ", " +
         std::to_string(s.support.size()) + " support and " + std::to_string(s.hoi.size()) + " hoi relations";
}

const char* tool_stamp() { return "holistic " HOLISTIC_VERSION; }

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

ImageCues image_cues(const Scene& obs, const std::string& output, const std::string& mode) {
  namespace fs = std::filesystem;
  ImageCues cues;
  if (mode == "off") return cues;
  const bool required = mode == "on";
  if (!obs.image || obs.image->path.empty()) {
    if (required) throw InputError("--lines", "", "on, but the observations name no image (image.path)");
    return cues;
  }
  fs::path image(obs.image->path);
  if (image.is_relative()) image = fs::path(folder_of(output)) / image;
  std::error_code ec;
  if (!fs::exists(image, ec)) {
    if (required) throw InputError(image.string(), "", "--lines on, but the image is not there");
    return cues;
  }
  std::vector<LineSegment> segments;
  int width = 0, height = 0;
  std::string why;
  if (!line_segments_via_module(image.string(), &segments, &width, &height, &why))
    throw InputError(image.string(), "", "the image's lines (--lines " + mode + "): " + why);
  if (width != obs.image->width || height != obs.image->height)
    throw InputError(image.string(), "",
                     "the image is " + std::to_string(width) + "x" + std::to_string(height) +
                         " pixels, the observations say " + std::to_string(obs.image->width) + "x" +
                         std::to_string(obs.image->height) + " (--lines off ignores the image)");
  cues.line_segments = std::move(segments);
  cues.line_source = "lsd";
  return cues;
}

RunResult run_file(const std::string& input, const std::string& output, ImportArgs* import,
                   const SceneInitOptions& init_options, const InferOptions& infer_options,
                   ImportReport* imported) {
  const Scene obs = load_observations(input, import, output, imported);
  RunResult result = init_and_infer(obs, init_options, infer_options, image_cues(obs, output, import->lines));
  result.scene.meta["tool"] = "holistic " HOLISTIC_VERSION;
  result.initial.meta["tool"] = "holistic " HOLISTIC_VERSION;
  return result;
}

}  // namespace holistic::cli

namespace holistic::cli {

BatchJobResult batch_document(const BatchInput& in, const std::string& output, bool as_run,
                              const ImportArgs& import_args, const SceneInitOptions& init_options,
                              const InferOptions& infer_options) {
  BatchJobResult r;
  try {
    if (as_run) {
      ImportArgs import = import_args;  // load_observations fills it per input
      ImportReport imported;
      const RunResult result = run_file(in.path, output, &import, init_options, infer_options, &imported);
      r.warnings = imported.warnings;
      r.document = scene_to_text(result.scene);
    } else {
      if (in.total3d) throw InputError(in.path, "", "a Total3D folder holds no 3D state to infer from; use --route run");
      if (detect_input_kind(in.path) == InputKind::kImage)
        throw InputError(in.path, "", "a photo holds no 3D state to infer from; use --route run");
      r.document = scene_to_text(infer_file(in.path, infer_options).scene);
    }
  } catch (const InputError& e) {
    r.message = e.what();
    return r;
  } catch (const std::invalid_argument& e) {  // a non-finite number to write
    r.message = in.path + ": " + e.what();
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace holistic::cli
