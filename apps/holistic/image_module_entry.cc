// The module side of image_module.h: built into holistic-images.so with the render layer
// and OpenCV; the `holistic` binary itself links neither.
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <vector>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>
#include "render/image_io.h"

#include "image_module.h"
#include "render/lines.h"
#include "render/render.h"
#include "scene/io.h"

namespace {

char* copy_text(const std::string& s) {
  char* p = static_cast<char*>(std::malloc(s.size() + 1));
  if (p) std::memcpy(p, s.c_str(), s.size() + 1);
  return p;
}

int fail(int code, const std::string& message, char** out) {
  *out = copy_text(nlohmann::json{{"error", message}}.dump());
  return code;
}

int render_to_folder(const char* request_json, char** out) {
  *out = nullptr;
  try {
    const nlohmann::json j = nlohmann::json::parse(request_json);
    holistic::render::RenderRequest r;
    r.scene_path = j.at("scene").get<std::string>();
    r.out_dir = j.at("out_dir").get<std::string>();
    r.truth_path = j.value("truth", std::string());
    r.trace_path = j.value("trace", std::string());
    r.ply = j.value("ply", true);
    const holistic::render::RenderReport report = holistic::render::render_to_folder(r);
    *out = copy_text(nlohmann::json{{"written", report.written}, {"warnings", report.warnings}}.dump());
    return 0;
  } catch (const holistic::InputError& e) {
    return fail(2, e.what(), out);
  } catch (const std::runtime_error& e) {
    // Writing failed (the folder or a file cannot be written): the user's path.
    return fail(2, e.what(), out);
  } catch (const std::exception& e) {
    return fail(1, e.what(), out);
  }
}

int image_size(const char* path, int* width, int* height) {
  try {
    return holistic::render::read_image_dimensions(path, width, height) ? 1 : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

void free_text(char* text) { std::free(text); }

int line_segments(const char* path, double** xy, int* count, int* width, int* height) {
  *xy = nullptr;
  *count = 0;
  try {
    // Read in colour, as render reads the photo it draws lines.png on.
    const cv::Mat colour = holistic::render::read_image_bgr(path);
    if (colour.empty()) return 0;
    *width = colour.cols;
    *height = colour.rows;
    const std::vector<holistic::LineSegment> lines = holistic::render::detect_line_segments(colour);
    *xy = static_cast<double*>(std::malloc(sizeof(double) * 4 * std::max<size_t>(lines.size(), 1)));
    if (!*xy) return 0;
    for (size_t i = 0; i < lines.size(); ++i) {
      (*xy)[4 * i] = lines[i].a_px.x();
      (*xy)[4 * i + 1] = lines[i].a_px.y();
      (*xy)[4 * i + 2] = lines[i].b_px.x();
      (*xy)[4 * i + 3] = lines[i].b_px.y();
    }
    *count = static_cast<int>(lines.size());
    return 1;
  } catch (const std::exception&) {
    std::free(*xy);
    *xy = nullptr;
    return 0;
  }
}

void free_numbers(double* numbers) { std::free(numbers); }

const HolisticImagesApi kApi{kHolisticImagesAbi, &render_to_folder, &image_size, &free_text, &line_segments,
                             &free_numbers};

}  // namespace

extern "C" __attribute__((visibility("default"))) const HolisticImagesApi* holistic_images_api(void) {
  return &kApi;
}
