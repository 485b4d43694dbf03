// The Python extension holistic._holistic: what its parts share. Documents cross the
// boundary as text (the scene format's JSON), read and written by the scene layer's own
// reader and writer, so a dict from Python is checked exactly as a file is and a result
// is the text the tool writes. The pure-Python side (python/holistic/__init__.py) turns
// the text into dicts and numpy arrays.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "scene/scene.h"

namespace holistic::python {

namespace py = pybind11;

// Bad options (the CLI's exit-2 message for a bad --config), raised as holistic.OptionsError.
class OptionsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a document comes from: a file (read as the tool reads it; messages name the
// path) or text given in Python (messages name `name`, e.g. "<dict>").
struct Source {
  bool is_path = false;
  std::string value;  // the path or the JSON text
  std::string name;   // for text: how messages name it
  std::string label() const { return is_path ? value : name; }
};
Scene load_scene(const Source& source);

// An options object given as JSON text ("" or "null": none), named `name` in messages.
// Throws OptionsError when the text is not a JSON object.
bool parse_options(const std::string& text, const std::string& name, nlohmann::json* out);

// Raises holistic.SceneError with this message as it is (e.g. the image module's, which
// already names the file); call with the GIL held.
[[noreturn]] void throw_scene_error(const std::string& message);

void register_scene(py::module_& m);     // validate, normalize, corners, exceptions
void register_pipeline(py::module_& m);  // init, infer, run, evaluate, render
void register_batch(py::module_& m);     // the batch layer's plan, resume, summary

}  // namespace holistic::python
