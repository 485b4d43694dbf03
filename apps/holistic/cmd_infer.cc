#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct InferArgs {
  std::string input, output, trace;
  PipelineFlags flags;
  bool quiet = false;
};

void print_summary(const InferResult& r, std::ostream& out) {
  const InferReport& rep = r.report;
  char line[256];
  out << "energy (unweighted)      before        after\n";
  for (int t = 0; t < kNumTerms; ++t) {
    std::snprintf(line, sizeof line, "  %-18s %12.4f %12.4f\n", std::string(term_name(t)).c_str(),
                  rep.terms_before[t], rep.terms_after[t]);
    out << line;
  }
  std::snprintf(line, sizeof line, "  %-18s %12.4f %12.4f   (%lld proposals)\n", "total (weighted)",
                rep.total_before, rep.total_after, static_cast<long long>(rep.proposals));
  out << line;
  for (const auto& o : r.scene.objects) {
    if (!o.box3d) continue;
    const YawBox& b = *o.box3d;
    std::snprintf(line, sizeof line,
                  "  object %-6s %-12s centre (%6.2f %6.2f %6.2f) m  size (%5.2f %5.2f %5.2f) m  "
                  "yaw %6.1f deg%s\n",
                  o.id.c_str(), o.label.c_str(), b.center.x(), b.center.y(), b.center.z(),
                  b.size.x(), b.size.y(), b.size.z(), b.yaw * 180 / M_PI,
                  o.source == "top_down" ? "  [top-down]" : "");
    out << line;
  }
  for (const auto& h : r.scene.humans) {
    if (!h.pose) continue;
    const Vec3& p = h.pose->pelvis_in_world;
    std::snprintf(line, sizeof line, "  human  %-6s pelvis (%6.2f %6.2f %6.2f) m  yaw %6.1f deg  scale %.3f\n",
                  h.id.c_str(), p.x(), p.y(), p.z(), h.pose->yaw * 180 / M_PI, h.pose->scale);
    out << line;
  }
  for (const auto& e : r.scene.hoi)
    out << "  hoi    " << e.human << " " << e.action << " " << e.object << "\n";
}

int run_infer(const InferArgs& a) {
  InferOptions options;
  std::string why;
  if (!make_infer_options(a.flags, false, &options, &why)) {
    std::cerr << "holistic infer: " << why << "\n";
    return kExitBadInput;
  }
  options.record_trace = !a.trace.empty();
  InferResult result;
  try {
    result = infer_file(a.input, options);
  } catch (const InputError& e) {
    std::cerr << "holistic infer: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Both files or neither: a failure leaves the output and a trace from before as they were.
  try {
    std::vector<std::pair<std::string, std::string>> files = {{a.output, scene_to_text(result.scene)}};
    if (!a.trace.empty()) files.emplace_back(a.trace, trace_csv(result.report.trace));
    write_texts_atomic(files, Sync::kNone);
  } catch (const std::exception& e) {
    std::cerr << "holistic infer: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!a.quiet) {
    print_summary(result, std::cout);
    std::cout << "wrote " << a.output << (a.trace.empty() ? "" : " and " + a.trace) << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_infer(CLI::App& app);
HOLISTIC_COMMAND("infer", "Optimise a scene's 3D parse graph by four-phase MCMC joint inference",
                 register_infer, 20);

Runner register_infer(CLI::App& app) {
  auto a = std::make_shared<InferArgs>();
  app.add_option("input", a->input, "Scene document with 2D observations and a rough 3D state")
      ->required();
  app.add_option("-o,--output", a->output, "Where to write the optimised scene document")->required();
  app.add_option("--seed", a->flags.seed, "Random seed (default 1); same input and seed, same output")
      ->each([a](const std::string&) { a->flags.seed_given = true; });
  app.add_flag("--no-hoi", a->flags.no_hoi, "Ablation: no interaction energy, matching or top-down sampling");
  app.add_flag("--no-physics", a->flags.no_physics, "Ablation: no support or collision energy");
  app.add_option("--trace", a->trace, "Write the annealing trace (energy per accepted proposal) as CSV");
  app.add_option("--config", a->flags.config,
                 "JSON file of inference options (schedule, steps, weights); see docs/inference.md");
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  app.footer(
      "The output is the input document with every object's box3d, every person's joints3d,\n"
      "the camera's cam_from_world (and pitch, roll), the layout, relations (support, hoi)\n"
      "and energy filled in. It is written atomically (a temporary file renamed into place):\n"
      "a failed or killed run leaves no output file. It is not synced to disk (fsync); `holistic\n"
      "batch`, which resumes from the files it finds, syncs each.\n"
      "Example: holistic infer examples/demo/scene.json -o out.json --seed 7 --trace trace.csv");
  return [a]() { return run_infer(*a); };
}

}  // namespace holistic::cli
