#include "image_module.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include <nlohmann/json.hpp>

namespace holistic::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kModuleName = "holistic-images.so";

std::vector<std::string> candidates() {
  if (const char* env = std::getenv("HOLISTIC_IMAGES_MODULE"); env && *env) return {env};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {kModuleName};  // the loader's own search path
  const fs::path dir = exe.parent_path();
  return {(dir.parent_path() / "lib" / kModuleName).string(), (dir / kModuleName).string()};
}

struct Loaded {
  const HolisticImagesApi* api = nullptr;
  std::string why;
};

Loaded load() {
  Loaded l;
  std::string tried;
  for (const std::string& path : candidates()) {
    std::error_code ec;
    if (path.find('/') != std::string::npos && !fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    // RTLD_LOCAL: the module's copies of the lower layers stay its own.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      l.why = "cannot load the image module " + path + ": " + ::dlerror();
      return l;
    }
    using Entry = const HolisticImagesApi* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, "holistic_images_api"));
    const HolisticImagesApi* api = entry ? entry() : nullptr;
    if (!api || api->abi_version != kHolisticImagesAbi) {
      l.why = path + ": not a holistic image module of this version (rebuild holistic)";
      return l;
    }
    l.api = api;
    return l;
  }
  l.why = "the image module " + std::string(kModuleName) + " is missing (looked for " + tried +
          "; set HOLISTIC_IMAGES_MODULE or rebuild holistic): pictures cannot be drawn or read";
  return l;
}

}  // namespace

const HolisticImagesApi* image_module(std::string* why) {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  if (!loaded.api && why) *why = loaded.why;
  return loaded.api;
}

RenderOutcome render_via_module(const RenderCall& call) {
  RenderOutcome o;
  const HolisticImagesApi* api = image_module(&o.error);
  if (!api) {
    o.code = 1;
    return o;
  }
  const nlohmann::json request{{"scene", call.scene}, {"out_dir", call.out_dir}, {"truth", call.truth},
                               {"trace", call.trace}, {"ply", call.ply}};
  char* text = nullptr;
  o.code = api->render_to_folder(request.dump().c_str(), &text);
  nlohmann::json reply;
  if (text) {
    reply = nlohmann::json::parse(text, nullptr, false);
    api->free_text(text);
  }
  if (o.code != 0) {
    o.error = reply.is_object() && reply.contains("error") ? reply["error"].get<std::string>()
                                                           : std::string("the image module failed");
    return o;
  }
  if (reply.is_object()) {
    o.written = reply.value("written", std::vector<std::string>{});
    o.warnings = reply.value("warnings", std::vector<std::string>{});
  }
  return o;
}

bool line_segments_via_module(const std::string& path, std::vector<LineSegment>* segments, int* width,
                              int* height, std::string* why) {
  const HolisticImagesApi* api = image_module(why);
  if (!api) return false;
  double* xy = nullptr;
  int count = 0;
  if (!api->line_segments(path.c_str(), &xy, &count, width, height)) {
    if (why) *why = "cannot read the image " + path;
    return false;
  }
  segments->resize(count);
  for (int i = 0; i < count; ++i)
    (*segments)[i] = {Vec2(xy[4 * i], xy[4 * i + 1]), Vec2(xy[4 * i + 2], xy[4 * i + 3])};
  api->free_numbers(xy);
  return true;
}

bool image_size_via_module(const std::string& path, int* width, int* height) {
  const HolisticImagesApi* api = image_module(nullptr);
  return api && api->image_size(path.c_str(), width, height) != 0;
}

}  // namespace holistic::cli
