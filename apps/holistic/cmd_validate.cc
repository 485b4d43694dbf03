#include <iostream>

#include "commands.h"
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
      const Scene s = read_scene_file(*path);
      int with_box = 0, with_bbox = 0, with_pose = 0, with_kp = 0;
      for (const auto& o : s.objects) {
        with_box += o.box3d.has_value();
        with_bbox += o.bbox2d.has_value();
      }
      for (const auto& h : s.humans) {
        with_pose += h.pose.has_value();
        with_kp += h.keypoint_layout.has_value();
      }
      std::cout << *path << ": valid holistic-scene/1: " << s.objects.size() << " objects ("
                << with_bbox << " with bbox2d, " << with_box << " with box3d), " << s.humans.size()
                << " humans (" << with_kp << " with keypoints2d, " << with_pose
                << " with joints3d), layout " << (s.layout ? "present" : "absent") << ", "
                << s.support.size() << " support and " << s.hoi.size() << " hoi relations\n";
      return kExitOk;
    } catch (const InputError& e) {
      std::cerr << "holistic validate: " << e.what() << "\n";
      return kExitBadInput;
    }
  };
}

}  // namespace holistic::cli
