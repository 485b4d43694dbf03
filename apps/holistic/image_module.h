// The image code (OpenCV's drawing and codecs, tinygltf: the render layer) lives in a
// shared module, holistic-images.so, that the tool loads with dlopen only when a command
// draws or reads pictures (`render`, `batch --render`, an image size that is neither
// JPEG nor PNG). Every other command starts without loading OpenCV and the hundred-odd
// libraries it pulls in (docs/benchmark.md, "Speed").
//
// The boundary is plain C (text in, text out) so that the module may carry its own
// C++ runtime and copies of the lower layers without any object crossing it.
#pragma once

#include <string>
#include <vector>

#include "init/manhattan.h"

extern "C" {

// Bumped whenever a function below changes; the loader refuses another version.
constexpr int kHolisticImagesAbi = 2;

struct HolisticImagesApi {
  int abi_version;
  // Renders as `holistic render` does. request_json: {"scene", "out_dir", "truth",
  // "trace", "ply"} (render::RenderRequest). Returns 0, 2 for bad input or a
  // write failure, 1 for an internal error; *out is then {"written": [...],
  // "warnings": [...]} or {"error": message}, to be released with free_text.
  int (*render_to_folder)(const char* request_json, char** out);
  // Image size of any format OpenCV reads; 0 when it cannot.
  int (*image_size)(const char* path, int* width, int* height);
  void (*free_text)(char* text);
  // Straight line segments of the image (OpenCV's LSD on its grey levels): *count of
  // them as x1, y1, x2, y2 (pixels) in *xy, to be released with free_numbers, and the
  // image size. Returns 1, or 0 when the image cannot be read.
  int (*line_segments)(const char* path, double** xy, int* count, int* width, int* height);
  void (*free_numbers)(double* numbers);
};

// The module's one exported symbol.
const HolisticImagesApi* holistic_images_api(void);
}

namespace holistic::cli {

// The loaded module, or nullptr with the reason in *why (the module path and dlerror).
// Loaded once, on first use; thread-safe. Found at $HOLISTIC_IMAGES_MODULE, else
// <folder of the binary>/../lib/holistic-images.so, else beside the binary.
const HolisticImagesApi* image_module(std::string* why);

struct RenderCall {
  std::string scene, out_dir, truth, trace;
  bool ply = true;
};
struct RenderOutcome {
  int code = 0;                        // 0, 2 (bad input, cannot write), 1 (internal)
  std::string error;                   // when code != 0
  std::vector<std::string> written, warnings;
};
// render::render_to_folder through the module; a missing module is code 1 with the reason.
RenderOutcome render_via_module(const RenderCall& call);

// The image's line segments through the module (init/manhattan.h takes them); false
// with the reason when the module is missing or cannot read the image.
bool line_segments_via_module(const std::string& path, std::vector<LineSegment>* segments, int* width,
                              int* height, std::string* why);

// Image size through the module (for the import adapters' formats other than JPEG and
// PNG); false when the module is missing or cannot read the file.
bool image_size_via_module(const std::string& path, int* width, int* height);

}  // namespace holistic::cli
