// Reads a scene document with the installed library and prints what it holds and the
// first object's corners, so that the test can check headers, libraries and the
// embedded category table all came through the install.
#include <cstdio>

#include "geometry/box.h"
#include "scene/categories.h"
#include "scene/io.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const holistic::Scene s = holistic::read_scene_file(argv[1]);
    std::printf("objects %zu humans %zu\n", s.objects.size(), s.humans.size());
    for (const auto& o : s.objects)
      if (o.box3d) {
        const auto c = o.box3d->corners();
        std::printf("%s %s category %d corner0 %.3f %.3f %.3f\n", o.id.c_str(), o.label.c_str(), o.category,
                    c[0].x(), c[0].y(), c[0].z());
        break;
      }
  } catch (const holistic::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
