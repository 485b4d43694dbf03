#include "scene/scene.h"

namespace holistic {

// Linear scans: scenes hold tens of objects, and an index would have to be kept in step
// with every edit the sampler makes to the vectors.
int Scene::find_object(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (objects[i].id == id) return i;
  }
  return -1;
}

int Scene::find_human(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(humans.size()); ++i) {
    if (humans[i].id == id) return i;
  }
  return -1;
}

}  // namespace holistic
