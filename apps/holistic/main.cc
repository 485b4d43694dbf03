// `holistic`: a thin dispatcher from subcommand to its runner (commands.h).
#include <algorithm>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "image_module.h"
#include "init/adapters.h"

#ifndef HOLISTIC_VERSION
#define HOLISTIC_VERSION "0.0.0"
#endif

namespace holistic::cli {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace holistic::cli

int main(int argc, char** argv) {
  using namespace holistic::cli;
  // Image sizes of formats other than JPEG and PNG come from the image module, which is
  // loaded only if such an image is met.
  holistic::set_image_size_fallback(&image_size_via_module);
  CLI::App app{
      "holistic " HOLISTIC_VERSION " - single-view 3D holistic++ scene understanding.\n"
      "Recovers camera, room layout, 3D objects and 3D people with their relations from one\n"
      "image's 2D detections and keypoints, by MCMC over a physics + interaction + 2D energy.\n"
      "Documents follow docs/scene-format.md (holistic-scene/1).",
      "holistic"};
  app.set_version_flag("--version", "holistic " HOLISTIC_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 internal failure, 2 bad input or usage.\n"
             "Run `holistic <command> --help` for a command's options.");
  std::vector<Command> sorted = commands();
  std::sort(sorted.begin(), sorted.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  // Only the command named builds its options (a few hundred CLI11 objects in all, a
  // measurable part of start-up); --help, a mistyped command and the like get them all.
  const std::string first = argc > 1 ? argv[1] : "";
  const bool named = std::any_of(sorted.begin(), sorted.end(), [&](const Command& c) { return c.name == first; });
  std::map<CLI::App*, Runner> runners;
  if (first != "--version")
    for (const Command& c : sorted) {
      if (named && c.name != first) continue;
      CLI::App* sub = app.add_subcommand(c.name, c.about);
      runners[sub] = c.registrar(*sub);
    }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (auto& [sub, run] : runners) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const std::exception& e) {
      std::cerr << "holistic " << sub->get_name() << ": internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  return kExitBadInput;
}
