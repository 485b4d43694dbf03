// init, infer, run, evaluate and render: the tool's own code paths (apps/holistic/
// pipeline.h), the GIL released while they compute.
#include <pybind11/stl.h>

#include "binding.h"
#include "eval/metrics.h"
#include "image_module.h"
#include "inference/convert.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::python {
namespace {

using nlohmann::json;
using namespace holistic::cli;

// The import options as `holistic run` and `init` take them on the command line, keyed
// by the flag's name without dashes (docs/python.md).
ImportArgs import_args(const std::string& text) {
  ImportArgs a;
  json j;
  if (!parse_options(text, "import_options", &j)) return a;
  if (!j.is_object()) throw OptionsError("import_options: must be a dict");
  ImportOptions& o = a.options;
  for (const auto& [key, value] : j.items()) {
    const std::string where = "import_options: " + key + ": ";
    auto text_value = [&](std::string* field) {
      if (!value.is_string()) throw OptionsError(where + "must be a string (a path)");
      *field = value.get<std::string>();
    };
    if (key == "total3d") text_value(&o.total3d_dir);
    else if (key == "detections") text_value(&o.detections_json);
    else if (key == "openpose") text_value(&o.openpose_json);
    else if (key == "coco") text_value(&o.coco_json);
    else if (key == "sunrgbd_calib") text_value(&o.sunrgbd_calib);
    else if (key == "sunrgbd_label") text_value(&o.sunrgbd_label);
    else if (key == "image") text_value(&o.image);
    else if (key == "K") text_value(&o.intrinsics_file);
    else if (key == "size") text_value(&a.size);
    else if (key == "sunrgbd_rotation") {
      if (!value.is_boolean()) throw OptionsError(where + "must be true or false");
      o.sunrgbd_rotation = value.get<bool>();
    } else if (key == "coco_image_id") {
      if (!value.is_number_integer()) throw OptionsError(where + "must be a whole number");
      a.coco_image_id = value.get<long long>();
    } else if (key == "fov" || key == "min_score") {
      if (!value.is_number()) throw OptionsError(where + "must be a number");
      (key == "fov" ? o.default_fov_deg : o.min_score) = value.get<double>();
    } else {
      throw OptionsError(where + "unknown option");
    }
  }
  return a;
}

PipelineFlags seed_flags(std::optional<std::uint64_t> seed) {
  PipelineFlags f;
  if (seed) f.seed = *seed, f.seed_given = true;
  return f;
}

InferOptions infer_options(const std::string& options_text, const std::string& options_name,
                           const PipelineFlags& flags, bool as_run) {
  json config;
  const bool given = parse_options(options_text, options_name, &config);
  InferOptions o;
  std::string why;
  if (!make_infer_options(given ? &config : nullptr, options_name, flags, as_run, &o, &why)) throw OptionsError(why);
  return o;
}

json phases_json(const InferReport& r) {
  json phases = json::array();
  for (const PhaseReport& p : r.phases)
    phases.push_back({{"name", p.name}, {"proposals", p.proposals}, {"accepted", p.accepted},
                      {"energy_before", p.energy_before}, {"energy_after", p.energy_after}, {"matched", p.matched}});
  return phases;
}

json infer_report_json(const InferReport& r) {
  json before = json::object(), after = json::object();
  for (int t = 0; t < kNumTerms; ++t) {
    before[std::string(term_name(t))] = r.terms_before[t];
    after[std::string(term_name(t))] = r.terms_after[t];
  }
  return {{"terms_before", before}, {"terms_after", after}, {"total_before", r.total_before},
          {"total_after", r.total_after}, {"proposals", r.proposals}, {"phases", phases_json(r)}};
}

json init_report_json(const InitReport& r) {
  json j = report_json(r);
  j["milliseconds"] = {{"total", r.milliseconds}, {"camera", r.camera_ms}, {"objects", r.objects_ms},
                       {"humans", r.humans_ms}, {"layout", r.layout_ms}};
  j["warnings"] = r.warnings;
  j["summary"] = describe(r);
  return j;
}

// Returns (document text, report JSON text, trace CSV).
py::tuple infer_binding(const Source& source, const std::string& options_text, std::optional<std::uint64_t> seed,
                        bool trace) {
  InferOptions options = infer_options(options_text, "options", seed_flags(seed), false);
  options.record_trace = trace;
  std::string text, report, csv;
  {
    py::gil_scoped_release release;
    InferResult r;
    if (source.is_path) {
      r = infer_file(source.value, options);  // `holistic infer`'s own path
    } else {
      const Scene scene = load_scene(source);
      try {
        r = infer(scene, options);
      } catch (const SceneNotReady& e) {
        throw InputError(source.name, "", e.what());
      }
      r.scene.meta["tool"] = tool_stamp();
    }
    text = scene_to_text(r.scene);
    report = infer_report_json(r.report).dump();
    if (trace) csv = trace_csv(r.report.trace);
  }
  return py::make_tuple(text, report, csv);
}

Scene observations(const Source& source, const std::string& output, ImportArgs* import, ImportReport* imported) {
  if (source.is_path) return load_observations(source.value, import, output, imported);
  if (any_import_source(import->options))
    throw InputError(source.name, "", "a scene document takes no further import sources; run `holistic import` first");
  std::string why;
  if (!finish_import_args(import, &why)) throw InputError("options", "", why);
  return load_scene(source);
}

// Returns (document text, report JSON text, import warnings).
py::tuple init_binding(const Source& source, const std::string& output, const std::string& import_text,
                       std::optional<std::uint64_t> seed, std::optional<double> pitch_deg,
                       std::optional<double> roll_deg, std::optional<double> height_m, bool refine_camera) {
  ImportArgs import = import_args(import_text);
  SceneInitOptions options;
  options.seed = seed.value_or(1);
  InitCameraArgs camera;
  camera.pitch_deg = pitch_deg.value_or(NAN);
  camera.roll_deg = roll_deg.value_or(NAN);
  camera.height_m = height_m.value_or(NAN);
  camera.no_refine = !refine_camera;
  std::string text, report;
  ImportReport imported;
  {
    py::gil_scoped_release release;
    Scene obs = observations(source, output, &import, &imported);
    std::string why;
    // As `holistic init`: the observations are read first, then the camera values go in.
    if (!apply_camera_args(camera, &obs, &options, &why) || !options.validate(&why)) throw OptionsError(why);
    InitResult r = init_scene(obs, options);
    r.scene.meta["tool"] = tool_stamp();
    text = scene_to_text(r.scene);
    report = init_report_json(r.report).dump();
  }
  return py::make_tuple(text, report, imported.warnings);
}

// Returns (document text, init's document text, report JSON text, import warnings, trace CSV).
py::tuple run_binding(const Source& source, const std::string& output, const std::string& options_text,
                      std::optional<std::uint64_t> seed, const std::string& import_text, bool trace) {
  ImportArgs import = import_args(import_text);
  const PipelineFlags flags = seed_flags(seed);
  SceneInitOptions init_options;
  init_options.seed = flags.seed;
  InferOptions options = infer_options(options_text, "options", flags, true);
  std::string why;
  if (!init_options.validate(&why)) throw OptionsError(why);
  options.record_trace = trace;
  std::string text, initial, report, csv;
  ImportReport imported;
  {
    py::gil_scoped_release release;
    RunResult r;
    if (source.is_path) {
      r = run_file(source.value, output, &import, init_options, options, &imported);  // `holistic run`'s path
    } else {
      r = init_and_infer(observations(source, output, &import, &imported), init_options, options);
      r.scene.meta["tool"] = tool_stamp();
      r.initial.meta["tool"] = tool_stamp();
    }
    text = scene_to_text(r.scene);
    initial = scene_to_text(r.initial);
    report = json{{"init", init_report_json(r.init)}, {"infer", infer_report_json(r.infer)}}.dump();
    if (trace) csv = trace_csv(r.infer.trace);
  }
  return py::make_tuple(text, initial, report, imported.warnings, csv);
}

std::string evaluate_binding(const Source& pred, const Source& truth, const std::string& options_text) {
  EvalOptions options;
  json j;
  if (parse_options(options_text, "options", &j)) {
    for (const auto& [key, value] : j.items()) {
      if (key != "match_radius_m" && key != "human_match_m") throw OptionsError("options: " + key + ": unknown option");
      if (!value.is_number()) throw OptionsError("options: " + key + ": must be a number");
      (key == "match_radius_m" ? options.match_radius_m : options.human_match_m) = value.get<double>();
    }
  }
  std::string why;
  if (!options.validate(&why)) throw OptionsError("options: " + why);
  py::gil_scoped_release release;
  return summary_json(evaluate_scene(load_scene(pred), load_scene(truth), options)).dump();
}

py::dict render_binding(const std::string& scene_path, const std::string& out_dir, const std::string& truth,
                        const std::string& trace, bool ply) {
  RenderCall call;
  call.scene = scene_path;
  call.out_dir = out_dir;
  call.truth = truth;
  call.trace = trace;
  call.ply = ply;
  RenderOutcome o;
  {
    py::gil_scoped_release release;
    o = render_via_module(call);
  }
  if (o.code == 2) throw_scene_error(o.error);  // what `holistic render` prints after its name
  if (o.code != 0) throw std::runtime_error(o.error);
  py::dict d;
  d["written"] = o.written;
  d["warnings"] = o.warnings;
  return d;
}

}  // namespace

void register_pipeline(py::module_& m) {
  m.attr("TOOL") = tool_stamp();
  m.def("infer", &infer_binding, py::arg("source"), py::arg("options"), py::arg("seed"), py::arg("trace"));
  m.def("init", &init_binding, py::arg("source"), py::arg("output"), py::arg("import_options"), py::arg("seed"),
        py::arg("pitch_deg"), py::arg("roll_deg"), py::arg("height_m"), py::arg("refine_camera"));
  m.def("run", &run_binding, py::arg("source"), py::arg("output"), py::arg("options"), py::arg("seed"),
        py::arg("import_options"), py::arg("trace"));
  m.def("evaluate", &evaluate_binding, py::arg("pred"), py::arg("truth"), py::arg("options"));
  m.def("render", &render_binding, py::arg("scene_path"), py::arg("out_dir"), py::arg("truth"), py::arg("trace"),
        py::arg("ply"));
  m.def("check_infer_options", [](const std::string& text, const std::string& name, std::optional<std::uint64_t> seed,
                                  bool as_run) { return infer_options(text, name, seed_flags(seed), as_run).to_json().dump(); },
        py::arg("options"), py::arg("name"), py::arg("seed"), py::arg("as_run"),
        "The inference options as the tool builds them from a config and --seed (JSON text); OptionsError if bad.");
}

}  // namespace holistic::python
