// `holistic batch`: many inputs through `infer` or `run` in one process (batch/batch.h),
// with the same result per input as the single command.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "batch/batch.h"
#include "commands.h"
#include "image_module.h"
#include "pipeline.h"
#include "progress.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

namespace fs = std::filesystem;

struct BatchArgs {
  std::vector<std::string> inputs;
  BatchOptions options;
  PipelineFlags flags;
  ImportArgs import;  // the run route reads each input as `holistic run INPUT` does
  bool quiet = false;
};

// The pictures go to <dir>.partial and are renamed into place once all are written, so
// a pictures folder under its final name is whole.
BatchJobResult render_pictures(const std::string& document, const std::string& dir) {
  BatchJobResult r;
  const std::string partial = dir + ".partial";
  std::error_code ec;
  fs::remove_all(partial, ec);
  RenderCall call;
  call.scene = document;
  call.out_dir = partial;
  const RenderOutcome o = render_via_module(call);
  r.warnings = o.warnings;
  if (o.code != 0) {
    fs::remove_all(partial, ec);
    r.internal = o.code == 1;
    r.message = o.error;
    return r;
  }
  fs::remove_all(dir, ec);
  fs::rename(partial, dir, ec);
  if (ec) {
    r.message = "cannot write " + dir + ": " + ec.message();
    return r;
  }
  r.ok = true;
  return r;
}

int run_batch_command(const BatchArgs& a) {
  BatchOptions options = a.options;
  std::string why;
  InferOptions infer_options;
  SceneInitOptions init_options;
  init_options.seed = a.flags.seed;
  const bool as_run = options.route == "run";
  if (!options.validate(&why) || !make_infer_options(a.flags, as_run, &infer_options, &why) ||
      !init_options.validate(&why)) {
    std::cerr << "holistic batch: " << why << "\n";
    return kExitBadInput;
  }
  BatchPlan plan;
  try {
    plan = plan_batch(a.inputs);
  } catch (const InputError& e) {
    std::cerr << "holistic batch: " << e.what() << "\n";
    return kExitBadInput;
  }

  const BatchJob job = [&](const BatchInput& in, const std::string& output, const std::string& pictures) {
    BatchJobResult r = batch_document(in, output, as_run, a.import, init_options, infer_options);
    if (!r.ok) return r;
    if (!options.render) return r;  // run_batch writes r.document
    try {
      write_text_atomic(output, r.document);
    } catch (const std::runtime_error& e) {
      r.ok = false;
      r.message = e.what();
      return r;
    }
    BatchJobResult pics = render_pictures(output, pictures);
    pics.warnings.insert(pics.warnings.begin(), r.warnings.begin(), r.warnings.end());
    if (!pics.ok) std::remove(output.c_str());  // done means the document and its pictures
    return pics;
  };

  Progress progress("batch", static_cast<int>(plan.inputs.size()), !a.quiet);
  for (const BatchProblem& p : plan.problems) progress.message("holistic batch: " + p.path + ": " + p.message);
  BatchReport report;
  try {
    report = run_batch(plan, options, job, [&](int finished, int total, const BatchEntry& e) {
      if (e.status == BatchStatus::kFailed) progress.message("holistic batch: " + e.message);
      if (!a.quiet) progress.update(finished);
    });
  } catch (const std::exception& e) {
    progress.finish();
    std::cerr << "holistic batch: " << e.what() << "\n";
    return kExitBadInput;
  }
  progress.finish();

  if (!a.quiet) {
    const double rate = report.wall_seconds > 0 ? (report.entries.size() - report.skipped) / report.wall_seconds : 0;
    char line[200];
    std::printf("batch: %zu inputs -> %s (route %s, %d threads)\n", report.entries.size() + report.problems.size(),
                options.out_dir.c_str(), options.route.c_str(), options.threads);
    std::printf("  %-9s %7d\n  %-9s %7d   (outputs already there)\n  %-9s %7d\n", "done", report.done, "skipped",
                report.skipped, "failed", report.failed);
    const nlohmann::json t = report.to_json(options)["timings"];
    std::snprintf(line, sizeof line, "  %-9s %7.2f s   %.1f scenes/s   per scene: mean %.1f ms, median %.1f ms, max %.1f ms\n",
                  "wall", report.wall_seconds, rate, t["per_scene_ms"]["mean"].get<double>(),
                  t["per_scene_ms"]["median"].get<double>(), t["per_scene_ms"]["max"].get<double>());
    std::fputs(line, stdout);
    if (report.failed) {
      std::printf("failures:\n");
      for (const BatchProblem& p : report.problems) std::printf("  %s: %s\n", p.path.c_str(), p.message.c_str());
      for (const BatchEntry& e : report.entries)
        if (e.status == BatchStatus::kFailed) std::printf("  %s\n", e.message.c_str());
    }
    std::printf("summary in %s\n", (fs::path(options.out_dir) / "summary.json").string().c_str());
  }
  if (report.internal_failure) return kExitInternal;
  return report.failed ? kExitBadInput : kExitOk;
}

}  // namespace

Runner register_batch(CLI::App& app);
HOLISTIC_COMMAND("batch", "Run infer or run on many scenes in one process: threads, progress, resume, summary",
                 register_batch, 45);

Runner register_batch(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  BatchOptions& o = a->options;
  app.add_option("inputs", a->inputs, "Scene documents, folders of them, Total3D-style folders, list files (.txt, .lst)")
      ->required();
  app.add_option("-o,--out", o.out_dir, "Folder for the results: OUTDIR/<name>.json and summary.json")->required();
  app.add_option("-j,--jobs", o.threads, "Worker threads (default 1)");
  app.add_option("--route", o.route, "infer (default): documents with a rough 3D state, as `holistic infer`; "
                                     "run: 2D observations or Total3D folders, as `holistic run`")
      ->check(CLI::IsMember({"infer", "run"}));
  app.add_flag("--render", o.render, "Also draw each result into OUTDIR/<name>/, as `holistic render` does");
  app.add_flag("--force", o.force, "Redo inputs whose results are already in OUTDIR");
  app.add_option("--seed", a->flags.seed, "Random seed of every input (default 1, as infer and run)")
      ->each([a](const std::string&) { a->flags.seed_given = true; });
  app.add_option("--config", a->flags.config, "JSON file of inference options, as for `holistic infer`");
  app.add_flag("--no-hoi", a->flags.no_hoi, "Ablation: no interaction energy, matching or top-down sampling");
  app.add_flag("--no-physics", a->flags.no_physics, "Ablation: no support or collision energy");
  app.add_flag("-q,--quiet", a->quiet, "No progress and no summary table (failures still go to stderr)");
  // Test hook: ends the process abruptly, as a kill would, after N results are written.
  app.add_option("--abort-after", o.abort_after)->group("");
  app.footer(
      "INPUTS, each expanded in turn:\n"
      "  a folder with detections.json   one Total3D-style input, named after the folder (--route run)\n"
      "  any other folder                every *.json directly inside it, sorted; with none, every photo\n"
      "                                  (*.jpg, *.jpeg, *.png) in it (--route run: detectors, make photo-deps)\n"
      "  a file ending in .txt or .lst   a list file: one path a line, relative to the list's folder;\n"
      "                                  blank lines and '#' lines skipped; lists do not nest\n"
      "  any other file                  one scene document, or a photo for --route run, named after its\n"
      "                                  stem (a/scene.json: scene)\n"
      "Results: OUTDIR/<name>.json, with --render pictures in OUTDIR/<name>/, and OUTDIR/summary.json\n"
      "(counts, each failure with its message, timings; a table of the same on stdout). Names that\n"
      "collide are all lengthened by their parent folders joined with \"__\" until unique (x/init.json\n"
      "and y/init.json: x__init, y__init), whatever the order of INPUTS; \"summary\" is lengthened the\n"
      "same way. The same input given twice is refused (exit 2).\n"
      "Every input runs with the same seed (--seed, default 1), so a result is byte for byte what\n"
      "`holistic infer IN -o OUTDIR/<name>.json` (or `run`) writes, for any -j. Results are written\n"
      "atomically (with --render the pictures are drawn aside and their folder renamed into place;\n"
      "an input is done when its document and folder are both there), so a killed batch resumes\n"
      "when run again: results already in OUTDIR are kept and skipped (--force redoes them), the\n"
      "rest redone, and it ends as an uninterrupted run would. summary.json describes the last run.\n"
      "A bad input is reported, recorded in summary.json with its message and skipped; the others\n"
      "go on. Exit codes: 0 all done, 2 some input bad (or bad usage), 1 internal failure.\n"
      "Progress: a bar with rate and ETA when stderr is a terminal, else a line every tenth.\n"
      "Example: holistic batch bench-scenes/*/init.json -o results -j 2");
  return [a]() { return run_batch_command(*a); };
}

}  // namespace holistic::cli
