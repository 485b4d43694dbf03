// holistic._holistic: the extension behind the Python package `holistic`.
#include "binding.h"
#include "image_module.h"
#include "init/adapters.h"

PYBIND11_MODULE(_holistic, m) {
  m.doc() = "holistic's C++ engine; use the package `holistic`, which wraps this module";
  // Image sizes of formats other than JPEG and PNG, as the tool reads them.
  holistic::set_image_size_fallback(&holistic::cli::image_size_via_module);
  holistic::python::register_scene(m);
  holistic::python::register_pipeline(m);
  holistic::python::register_batch(m);
}
