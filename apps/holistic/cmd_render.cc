#include <chrono>
#include <iostream>

#include "commands.h"
#include "image_module.h"

namespace holistic::cli {
namespace {

struct RenderArgs {
  RenderCall request;
  bool no_ply = false, quiet = false;
};

// The drawing runs in the image module (image_module.h), loaded only here.
int run_render(RenderArgs a) {
  a.request.ply = !a.no_ply;
  const auto start = std::chrono::steady_clock::now();
  const RenderOutcome report = render_via_module(a.request);
  if (report.code != 0) {
    // 2: bad input or a file that cannot be written (the user's path); 1: no module.
    std::cerr << "holistic render: " << report.error << "\n";
    return report.code == 2 ? kExitBadInput : kExitInternal;
  }
  for (const std::string& w : report.warnings) std::cerr << "holistic render: warning: " << w << "\n";
  if (!a.quiet) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cout << "wrote " << report.written.size() << " files to " << a.request.out_dir << " in " << static_cast<int>(ms)
              << " ms:\n";
    for (const std::string& p : report.written) std::cout << "  " << p << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_render(CLI::App& app);
HOLISTIC_COMMAND("render", "Draw a scene: overlay and top-down pictures, glTF/PLY export, 3D viewer page",
                 register_render, 60);

Runner register_render(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  app.add_option("scene", a->request.scene, "Scene document to draw (the output of infer, or any stage)")
      ->required();
  app.add_option("-o,--out", a->request.out_dir, "Folder to write the pictures and files into (created if missing)")
      ->required();
  app.add_option("--compare", a->request.truth,
                 "Ground-truth scene document, drawn over the estimate in every view (dashed, green)");
  app.add_option("--trace", a->request.trace,
                 "Annealing trace CSV of `holistic infer --trace`, plotted as trace.png "
                 "(default: the path in the document's meta.trace, if any)");
  app.add_flag("--no-ply", a->no_ply, "Do not write scene.ply");
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success (warnings still go to stderr)");
  app.footer(
      "Writes overlay.png, topdown.png, scene.glb, scene.ply, viewer.html (+ holistic-three.js)\n"
      "and, with a trace, trace.png; each atomically. Open viewer.html in a browser straight\n"
      "from disk. See docs/render.md.\n"
      "Example: holistic render out/demo/result.json --out out/demo --trace out/demo/trace.csv \\\n"
      "           --compare examples/demo/truth.json");
  return [a]() { return run_render(*a); };
}

}  // namespace holistic::cli
