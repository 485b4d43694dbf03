#include "photo_detector.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "scene/categories.h"
#include "scene/io.h"

#ifndef HOLISTIC_DEFAULT_PHOTO_DIR
#define HOLISTIC_DEFAULT_PHOTO_DIR ""
#endif

extern char** environ;

namespace holistic::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kInstallHint = "run: make photo-deps (about 560 MB of npm packages, docs/photo.md)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A file name no other process uses, removed when this goes out of scope.
struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& stem) {
    std::string t = (fs::temp_directory_path() / ("holistic-" + stem + "-XXXXXX")).string();
    const int fd = ::mkstemp(t.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + fs::temp_directory_path().string());
    ::close(fd);
    path = t;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

std::string node_binary() {
  if (const char* n = std::getenv("HOLISTIC_NODE"); n && *n) return n;
  return "node";
}

}  // namespace

std::string photo_dir() {
  if (const char* d = std::getenv("HOLISTIC_PHOTO_DIR"); d && *d) return d;
  std::error_code ec;
  const std::string built_in = HOLISTIC_DEFAULT_PHOTO_DIR;
  if (!built_in.empty() && fs::exists(fs::path(built_in) / "detect.mjs", ec)) return built_in;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "share" / "holistic" / "photo").string();
}

bool photo_detector_available(std::string* why) {
  std::error_code ec;
  const fs::path dir = photo_dir();
  if (!fs::exists(dir / "detect.mjs", ec)) {
    *why = "the photo detectors are not there (" + (dir / "detect.mjs").string() + "); " + kInstallHint;
    return false;
  }
  if (!fs::exists(dir / "node_modules" / "@vladmandic" / "human-models", ec) ||
      !fs::exists(dir / "node_modules" / "@tensorflow" / "tfjs-backend-wasm", ec)) {
    *why = "the photo detectors' packages are not installed in " + (dir / "node_modules").string() + "; " + kInstallHint;
    return false;
  }
  return true;
}

PhotoDetections run_photo_detector(const std::string& image, bool objects, bool people) {
  std::string why;
  if (!photo_detector_available(&why)) throw InputError(image, "", why);
  TempFile out("detect-out"), err("detect-err");
  const std::string script = (fs::path(photo_dir()) / "detect.mjs").string();
  std::vector<std::string> args = {node_binary(), script, image};
  if (!objects) args.push_back("--no-objects");
  if (!people) args.push_back("--no-people");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.path.c_str(), O_WRONLY | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.path.c_str(), O_WRONLY | O_TRUNC, 0600);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw InputError(image, "", "cannot start " + args[0] + " (Node.js, needed by the photo detectors): " +
                                    std::strerror(spawned) + "; " + kInstallHint);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  PhotoDetections d;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string stderr_text = slurp(err.path);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  if (code == 2) throw InputError(image, "", "the photo detectors cannot read it: " + stderr_text);
  if (code != 0)
    throw std::runtime_error("the photo detectors failed (exit " + std::to_string(code) + ") on " + image + ": " +
                             stderr_text);
  try {
    // The readers' parser (depth, size and duplicate-key limits), as for any JSON read.
    d.output = parse_json_document(slurp(out.path), "the photo detectors' output");
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("the photo detectors wrote no valid JSON: ") + e.what());
  }
  if (!d.output.is_object()) throw std::runtime_error("the photo detectors wrote no JSON object");
  d.output.erase("ms");
  return d;
}

Scene observations_from_detections(const std::string& image, const PhotoDetections& detections,
                                   const ImportOptions& import, const std::string& output_dir,
                                   ImportReport* report) {
  using nlohmann::json;
  const json& o = detections.output;
  json boxes = json::array(), people = json::array();
  // The detector's classes are COCO's: those the category table has no entry for
  // (animals, vehicles, food, ...) are left out rather than kept with the generic prior.
  const CategoryTable& table = CategoryTable::builtin();
  std::map<std::string, int> left_out;
  json left_out_boxes = json::array();  // for the overlay (render/overlay.h)
  if (o.contains("objects") && o["objects"].is_array())
    for (const json& e : o["objects"]) {
      const std::string cls = e.contains("class") && e["class"].is_string() ? e["class"].get<std::string>() : "";
      if (cls == "person") continue;  // people come from the pose model's keypoints
      if (!cls.empty() && table.find(cls) == table.unknown_index()) {
        ++left_out[cls];
        json b = {{"class", cls}};
        if (e.contains("bbox")) b["bbox"] = e["bbox"];
        if (e.contains("score")) b["score"] = e["score"];
        left_out_boxes.push_back(std::move(b));
        continue;
      }
      boxes.push_back(e);
    }
  if (o.contains("people") && o["people"].is_array())
    for (const json& p : o["people"]) {
      json kp = json::array();
      if (p.contains("keypoints") && p["keypoints"].is_array())
        for (const json& k : p["keypoints"])
          if (k.is_array())
            for (const json& v : k) kp.push_back(v);
      json e = {{"image_id", 1}, {"category_id", 1}, {"keypoints", kp}, {"score", p.value("score", 1.0)}};
      if (p.contains("bbox") && p["bbox"].is_array() && p["bbox"].size() == 4) {
        // COCO boxes are [x, y, width, height].
        const json& b = p["bbox"];
        if (b[0].is_number() && b[1].is_number() && b[2].is_number() && b[3].is_number())
          e["bbox"] = {b[0], b[1], b[2].get<double>() - b[0].get<double>(), b[3].get<double>() - b[1].get<double>()};
      }
      people.push_back(e);
    }
  // Through the readers, by file, as a user's detections would go.
  TempFile boxes_file("objects"), people_file("people");
  std::ofstream(boxes_file.path) << boxes.dump();
  std::ofstream(people_file.path) << people.dump();
  ImportOptions io = import;
  io.image = image;
  if (!boxes.empty()) io.detections_json = boxes_file.path.string();
  if (!people.empty()) io.coco_json = people_file.path.string();
  Scene s;
  if (boxes.empty() && people.empty()) {
    // Nothing detected: a document with the image alone (K as import would choose it).
    io.detections_json = boxes_file.path.string();
  }
  s = import_observations(io, output_dir, report);
  // The readers name the files they read: name the detectors instead of temporary files.
  if (report) {
    auto rename = [&](std::string& line) {
      for (const auto& [path, name] : {std::pair{boxes_file.path.string(), image + " (object detector)"},
                                       std::pair{people_file.path.string(), image + " (pose model)"}})
        for (size_t at = line.find(path); at != std::string::npos; at = line.find(path, at + name.size()))
          line.replace(at, path.size(), name);
    };
    for (std::string& w : report->warnings) rename(w);
    for (std::string& w : report->sources) rename(w);
  }
  if (report)
    for (const auto& [cls, n] : left_out)
      report->warnings.push_back(image + " (object detector): left out " + std::to_string(n) + " \"" + cls +
                                 "\" detection" + (n > 1 ? "s" : "") + ": the category table has no such category");
  s.meta["detect"] = {{"models", o.value("models", json::object())},
                      {"left_out", left_out},
                      {"left_out_boxes", left_out_boxes},
                      {"objects", boxes.size()},
                      {"people", people.size()}};
  return s;
}

}  // namespace holistic::cli
