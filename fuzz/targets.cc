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
  // What reads must write and read back the same way: the writer emits only documents
  // the reader accepts.
  const std::string written = scene_to_text(scene);
  const Scene again = parse_scene_text(written, "written.json");
  if (scene_to_text(again) != written) throw std::logic_error("scene document does not round-trip");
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
