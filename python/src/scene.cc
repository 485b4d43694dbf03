// Documents and errors: the Python exception classes, validate, normalize, box corners.
#include <pybind11/stl.h>

#include "binding.h"
#include "geometry/box.h"
#include "geometry/camera.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::python {
namespace {

// Created at import; owned by the module (their references live as long as it does).
PyObject* scene_error_type = nullptr;
PyObject* options_error_type = nullptr;

// Raises `type` with the message, and the file, JSON path and reason as attributes, so
// that Python code can test e.json_path without parsing the message.
void raise_with_fields(PyObject* type, const std::string& message, const std::string& file,
                       const std::string& json_path, const std::string& reason) {
  py::object cls = py::reinterpret_borrow<py::object>(type);
  py::object exc = cls(message);
  exc.attr("file") = file;
  exc.attr("json_path") = json_path;
  exc.attr("reason") = reason;
  PyErr_SetObject(type, exc.ptr());
}

PyObject* new_exception(py::module_& m, const char* name, const char* doc) {
  const std::string qualified = std::string("holistic.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, PyExc_ValueError, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(type));
  return type;
}

py::dict validate(const Source& source) {
  Scene s;
  {
    py::gil_scoped_release release;
    s = load_scene(source);
  }
  const cli::SceneCounts c = cli::count_contents(s);
  const int with_box = c.objects_with_box3d, with_bbox = c.objects_with_bbox2d;
  const int with_pose = c.humans_with_joints3d, with_kp = c.humans_with_keypoints2d;
  py::dict d;
  d["format"] = kSceneFormat;
  d["objects"] = s.objects.size();
  d["objects_with_bbox2d"] = with_bbox;
  d["objects_with_box3d"] = with_box;
  d["humans"] = s.humans.size();
  d["humans_with_keypoints2d"] = with_kp;
  d["humans_with_joints3d"] = with_pose;
  d["layout"] = s.layout.has_value();
  d["support"] = s.support.size();
  d["hoi"] = s.hoi.size();
  d["summary"] = cli::validate_summary(source.label(), s);  // the line `holistic validate` prints
  return d;
}

std::string normalize(const Source& source) {
  py::gil_scoped_release release;
  return scene_to_text(load_scene(source));
}

std::vector<std::array<double, 3>> box_corners(const std::array<double, 3>& center, const std::array<double, 3>& size,
                                               double yaw) {
  YawBox b;
  b.center = Vec3(center[0], center[1], center[2]);
  b.size = Vec3(size[0], size[1], size[2]);
  b.yaw = yaw;
  std::vector<std::array<double, 3>> out;
  for (const Vec3& c : b.corners()) out.push_back({c.x(), c.y(), c.z()});
  return out;
}

}  // namespace

void throw_scene_error(const std::string& message) {
  raise_with_fields(scene_error_type, message, "", "", message);
  throw py::error_already_set();
}

Scene load_scene(const Source& source) {
  return source.is_path ? read_scene_file(source.value) : parse_scene_text(source.value, source.name);
}

bool parse_options(const std::string& text, const std::string& name, nlohmann::json* out) {
  if (text.empty() || text == "null") return false;
  try {
    *out = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw OptionsError(name + ": not JSON: " + e.what());
  }
  return true;
}

void register_scene(py::module_& m) {
  scene_error_type = new_exception(
      m, "SceneError",
      "Bad input: a scene document, an input file or folder (the tool's exit code 2).\n"
      "str(e) is the tool's message, '<file>: <JSON path>: <reason>'; e.file, e.json_path\n"
      "(empty for file-level problems) and e.reason hold its parts.");
  options_error_type = new_exception(m, "OptionsError",
                                     "Bad options (the tool's exit code 2 for a bad --config or flag); "
                                     "str(e) names the options and the key.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_with_fields(scene_error_type, e.what(), e.file(), e.json_path(), e.reason());
    } catch (const OptionsError& e) {
      raise_with_fields(options_error_type, e.what(), "", "", e.what());
    }
  });

  py::class_<Source>(m, "Source", "Where a document comes from (internal)")
      .def(py::init([](bool is_path, std::string value, std::string name) {
             return Source{is_path, std::move(value), std::move(name)};
           }),
           py::arg("is_path"), py::arg("value"), py::arg("name") = "<scene>")
      .def_readonly("is_path", &Source::is_path)
      .def_readonly("name", &Source::name);

  m.attr("SCENE_FORMAT") = kSceneFormat;
  m.def("validate", &validate, py::arg("source"),
        "Reads and checks a document; what it holds (the counts `holistic validate` prints).");
  m.def("normalize", &normalize, py::arg("source"),
        "Reads a document and writes it back as the tool writes documents (text).");
  m.def("box_corners", &box_corners, py::arg("center"), py::arg("size"), py::arg("yaw"),
        "The 8 corners of a box3d (world frame, metres) in the scene format's order.");
  m.def("write_text_atomic",
        [](const std::string& path, const std::string& text) { write_text_atomic(path, text); },
        py::arg("path"), py::arg("text"),
        py::call_guard<py::gil_scoped_release>(),
        "Writes text to path atomically (a temporary beside it, synced to disk, then rename).");
}

}  // namespace holistic::python
