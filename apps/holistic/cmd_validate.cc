#include <iostream>

#include "commands.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::cli {

Runner register_validate(CLI::App& app);
HOLISTIC_COMMAND("validate", "Check a scene document against the format and report what it holds",
                 register_validate, 90);

Runner register_validate(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  app.add_option("scene", *path, "Scene document (JSON) to check")->required();
  app.footer("Prints what the document holds, or the first problem found, as\n"
             "<file>: <JSON path>: <reason>, and exits 2.");
  return [path]() {
    try {
      std::cout << validate_summary(*path, read_scene_file(*path)) << "\n";
      return kExitOk;
    } catch (const InputError& e) {
      std::cerr << "holistic validate: " << e.what() << "\n";
      return kExitBadInput;
    }
  };
}

}  // namespace holistic::cli
