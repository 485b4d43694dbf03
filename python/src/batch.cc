// The batch layer (src/batch/batch.h) for runners in Python: the same inputs and names,
// the same resume rule, the same per-input job and the same summary.json as `holistic
// batch`, with the inputs spread by the caller (holistic/dask.py).
#include <chrono>

#include <pybind11/stl.h>

#include "batch/batch.h"
#include "binding.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::python {
namespace {

using nlohmann::json;
using namespace holistic::cli;

BatchOptions batch_options(const std::string& out_dir, const std::string& route, bool force) {
  BatchOptions o;
  o.out_dir = out_dir;
  o.route = route;
  o.force = force;
  std::string why;
  if (!o.validate(&why)) throw OptionsError(why);
  return o;
}

py::dict input_dict(const BatchInput& in) {
  py::dict d;
  d["path"] = in.path;
  d["name"] = in.name;
  d["total3d"] = in.total3d;
  return d;
}

BatchInput input_from(const py::dict& d) {
  BatchInput in;
  in.path = d["path"].cast<std::string>();
  in.name = d["name"].cast<std::string>();
  in.total3d = d["total3d"].cast<bool>();
  return in;
}

py::dict plan(const std::vector<std::string>& arguments) {
  BatchPlan p;
  {
    py::gil_scoped_release release;
    p = plan_batch(arguments);
  }
  py::list inputs, problems;
  for (const BatchInput& in : p.inputs) inputs.append(input_dict(in));
  for (const BatchProblem& pr : p.problems) {
    py::dict d;
    d["path"] = pr.path;
    d["message"] = pr.message;
    problems.append(d);
  }
  py::dict d;
  d["inputs"] = inputs;
  d["problems"] = problems;
  return d;
}

void prepare(const std::string& out_dir, const py::list& inputs) {
  std::vector<BatchInput> all;
  for (const auto& in : inputs) all.push_back(input_from(in.cast<py::dict>()));
  py::gil_scoped_release release;
  prepare_batch_dir(batch_options(out_dir, "infer", false), all);
}

// One input, as a worker of `holistic batch` does it: the document computed by the
// batch command's own job and written atomically to OUTDIR/<name>.json. Returns the
// entry: status "done" or "failed", message, warnings, seconds, internal.
py::dict job(const py::dict& input, const std::string& out_dir, const std::string& route,
             const std::string& options_text, const std::string& options_name, std::optional<std::uint64_t> seed) {
  const BatchInput in = input_from(input);
  const BatchOptions options = batch_options(out_dir, route, false);
  const bool as_run = route == "run";
  PipelineFlags flags;
  if (seed) flags.seed = *seed, flags.seed_given = true;
  json config;
  const bool given = parse_options(options_text, options_name, &config);
  InferOptions infer_options;
  SceneInitOptions init_options;
  init_options.seed = flags.seed;
  std::string why;
  if (!make_infer_options(given ? &config : nullptr, options_name, flags, as_run, &infer_options, &why) ||
      !init_options.validate(&why))
    throw OptionsError(why);
  BatchJobResult r;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string output = batch_output_path(options, in.name);
    try {
      r = batch_document(in, output, as_run, ImportArgs{}, init_options, infer_options);
      if (r.ok) write_text_atomic(output, r.document);
    } catch (const std::exception& e) {
      // As run_batch does: a write failure is the input's failure; anything else a defect.
      const bool write_failure = r.ok;
      r.ok = false;
      r.internal = !write_failure;
      r.message = write_failure ? std::string(e.what()) : std::string("internal error: ") + e.what();
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  py::dict d;
  d["status"] = r.ok ? "done" : "failed";
  d["message"] = r.message;
  d["warnings"] = r.warnings;
  d["seconds"] = seconds;
  d["internal"] = r.internal;
  return d;
}

BatchStatus status_of(const std::string& s) {
  if (s == "done") return BatchStatus::kDone;
  if (s == "skipped") return BatchStatus::kSkipped;
  return BatchStatus::kFailed;
}

// summary.json from the entries (in plan order, each a job's dict plus its input, or
// {"input": ..., "status": "skipped"}); returns the summary as JSON text.
std::string summary(const std::string& out_dir, const std::string& route, int workers, double wall_seconds,
                    const py::list& entries, const py::list& problems) {
  const BatchOptions options = batch_options(out_dir, route, false);
  BatchReport report;
  report.threads = workers;
  report.wall_seconds = wall_seconds;
  for (const auto& item : entries) {
    const py::dict e = item.cast<py::dict>();
    BatchEntry entry;
    entry.input = input_from(e["input"].cast<py::dict>());
    entry.status = status_of(e["status"].cast<std::string>());
    if (e.contains("message")) entry.message = e["message"].cast<std::string>();
    if (e.contains("warnings")) entry.warnings = e["warnings"].cast<std::vector<std::string>>();
    if (e.contains("seconds")) entry.seconds = e["seconds"].cast<double>();
    if (e.contains("internal") && e["internal"].cast<bool>()) report.internal_failure = true;
    report.done += entry.status == BatchStatus::kDone;
    report.skipped += entry.status == BatchStatus::kSkipped;
    report.failed += entry.status == BatchStatus::kFailed;
    report.entries.push_back(std::move(entry));
  }
  for (const auto& item : problems) {
    const py::dict p = item.cast<py::dict>();
    report.problems.push_back({p["path"].cast<std::string>(), p["message"].cast<std::string>()});
  }
  report.failed += static_cast<int>(report.problems.size());
  write_batch_summary(report, options);
  return report.to_json(options).dump();
}

}  // namespace

void register_batch(py::module_& m) {
  m.def("plan_batch", &plan, py::arg("arguments"),
        "INPUTS as `holistic batch` takes them: {'inputs': [{'path', 'name', 'total3d'}], 'problems': [...]}.");
  m.def("batch_output_path", [](const std::string& out_dir, const std::string& name) {
          return batch_output_path(batch_options(out_dir, "infer", false), name);
        }, py::arg("out_dir"), py::arg("name"));
  m.def("batch_finished", [](const std::string& out_dir, const std::string& name) {
          return batch_finished_before(batch_options(out_dir, "infer", false), name);
        }, py::arg("out_dir"), py::arg("name"), "True when the input's result is already in OUTDIR (resume skips it).");
  m.def("batch_prepare", &prepare, py::arg("out_dir"), py::arg("inputs"));
  m.def("batch_job", &job, py::arg("input"), py::arg("out_dir"), py::arg("route"), py::arg("options"),
        py::arg("options_name"), py::arg("seed"));
  m.def("batch_summary", &summary, py::arg("out_dir"), py::arg("route"), py::arg("workers"), py::arg("wall_seconds"),
        py::arg("entries"), py::arg("problems"));
}

}  // namespace holistic::python
