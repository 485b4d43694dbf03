#include "fuzz/targets.h"

#include <stdexcept>

#include "inference/options.h"
#include "init/adapters.h"
#include "init/adapters_internal.h"
#include "scene/io.h"

namespace holistic::fuzz {
namespace {

std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs a reader, letting only the documented bad-input error through.
template <typename Fn>
void expect_input_error_only(Fn&& fn) {
  try {
    fn();
  } catch (const InputError&) {
  }
}

}  // namespace

void scene_document(const std::uint8_t* data, std::size_t size) {
  const std::string text = text_of(data, size);
  Scene scene;
  try {
    scene = parse_scene_text(text, "fuzz.json");
  } catch (const InputError&) {
    return;
  }
  // What reads must write, and what is written must read back as the same scene: the
  // writer emits only documents the reader accepts. (Byte equality of a second write is
  // not asked: a person's joints pass through the pose parametrisation, which may move
  // them in the last digit.)
  const std::string written = scene_to_text(scene);
  const Scene again = parse_scene_text(written, "written.json");
  if (again.objects.size() != scene.objects.size() || again.humans.size() != scene.humans.size() ||
      again.support.size() != scene.support.size() || again.hoi.size() != scene.hoi.size() ||
      again.has_rotation != scene.has_rotation || again.image.has_value() != scene.image.has_value())
    throw std::logic_error("scene document does not read back as written");
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (again.objects[i].id != scene.objects[i].id || again.objects[i].label != scene.objects[i].label ||
        again.objects[i].box3d.has_value() != scene.objects[i].box3d.has_value())
      throw std::logic_error("scene document objects do not read back as written");
  for (std::size_t i = 0; i < scene.humans.size(); ++i)
    if (again.humans[i].id != scene.humans[i].id || again.humans[i].actions != scene.humans[i].actions)
      throw std::logic_error("scene document people do not read back as written");
  // Written again, the document keeps its shape: the same values at the same JSON paths.
  const nlohmann::json a = nlohmann::json::parse(written).flatten();
  const nlohmann::json b = nlohmann::json::parse(scene_to_text(again)).flatten();
  if (a.size() != b.size()) throw std::logic_error("scene document changes shape when rewritten");
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key()) || b[it.key()].type() != it->type())
      throw std::logic_error("scene document changes shape when rewritten at " + it.key());
}

void infer_config(const std::uint8_t* data, std::size_t size) {
  InferOptions options;
  try {
    options.update_from_config_text(text_of(data, size), "config.json");
  } catch (const InputError&) {
    return;
  }
  std::string why;
  if (options.validate(&why)) {
    // Valid options write and read back to the same options.
    InferOptions back;
    back.update_from_json(options.to_json());
    if (back.to_json() != options.to_json()) throw std::logic_error("options do not round-trip");
  }
}

void total3d_detections(const std::uint8_t* data, std::size_t size) {
  adapter_detail::Gathered g;
  expect_input_error_only([&] { adapter_detail::parse_detections_text(text_of(data, size), "detections.json", &g); });
}

void openpose(const std::uint8_t* data, std::size_t size) {
  adapter_detail::Gathered g;
  expect_input_error_only([&] { adapter_detail::parse_openpose_text(text_of(data, size), "openpose.json", 0.3, &g); });
}

void coco(const std::uint8_t* data, std::size_t size) {
  adapter_detail::Gathered g;
  ImportOptions o;
  o.coco_json = "coco.json";
  expect_input_error_only([&] { adapter_detail::parse_coco_text(text_of(data, size), o, &g); });
}

void sunrgbd_label(const std::uint8_t* data, std::size_t size) {
  expect_input_error_only([&] { adapter_detail::parse_sun_labels_text(text_of(data, size), "label.txt"); });
}

void sunrgbd_calib(const std::uint8_t* data, std::size_t size) {
  Mat3 rtilt, K;
  expect_input_error_only([&] { adapter_detail::parse_sunrgbd_calib_text(text_of(data, size), "calib.txt", &rtilt, &K); });
}

void matrix_text(const std::uint8_t* data, std::size_t size) {
  expect_input_error_only([&] { parse_matrix_text(text_of(data, size), "cam_K.txt"); });
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"scene_document", scene_document}, {"infer_config", infer_config},
      {"total3d_detections", total3d_detections}, {"openpose", openpose},
      {"coco", coco}, {"sunrgbd_label", sunrgbd_label},
      {"sunrgbd_calib", sunrgbd_calib}, {"matrix_text", matrix_text}};
  return all;
}

}  // namespace holistic::fuzz
