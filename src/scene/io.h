// Reading and writing the scene document (`holistic-scene/1`, docs/scene-format.md).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace holistic {

// Bad input at the boundary. what() reads "<file>: <json path>: <reason>", e.g.
//   "in.json: /objects/3/bbox2d: x1 (120) must be less than x2 (80)".
// The JSON path is empty for file-level problems (missing file, not JSON).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string json_path, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& json_path() const { return json_path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, json_path_, reason_;
};

constexpr const char* kSceneFormat = "holistic-scene/1";

// Reads and validates a scene document. Throws InputError for every bad-input case of
// the spec: not JSON (with line and column), unknown format, missing field, wrong type or
// length, NaN/inf/out-of-range number, x1 >= x2, non-orthonormal rotation, duplicate ids,
// relations naming unknown ids, unknown keypoint layout, too deep or too large input.
// Choices where the spec leaves room: `format` is required; an optional field that is
// null counts as absent; action labels outside the spec's list are kept; ids are unique
// across objects and humans and may not be "floor" or "wall"; duplicate JSON keys and
// nesting deeper than 64 levels are errors; files over 256 MiB are refused unread.
Scene read_scene_file(const std::string& path);
// The same from text; `file` names the source in messages.
Scene parse_scene_text(const std::string& text, const std::string& file);
Scene parse_scene_json(const nlohmann::json& doc, const std::string& file);

// The JSON boundary every reader shares (scene documents, configs, adapters): the text
// of a file (refused over 256 MiB, read without buffering more than that), and JSON
// parsed with the limits above (nesting deeper than 64 levels, duplicate keys and
// numbers too large for a double are errors naming the JSON path; syntax errors give
// line and column). Both throw InputError.
std::string read_input_file(const std::string& path);
nlohmann::json parse_json_document(const std::string& text, const std::string& file);
// A file parsed so as it is read: an input refused early is not read to its end.
nlohmann::json parse_json_document_file(const std::string& path);

// The scene as a document: `scene.document` with every known field overwritten from
// the scene (unknown keys kept). Writes pitch and roll beside cam_from_world, and no
// rotation at all when has_rotation is false. Throws std::invalid_argument naming the
// JSON path of a non-finite number (JSON has none; it would come out as null).
nlohmann::json scene_to_json(const Scene& scene);

// Whether a write waits for the data to reach the disk (fsync) before the rename. Both
// are atomic against a failing or killed process: a reader sees the old file or the
// whole new one. kToDisk also survives a machine crash, at 1-6 ms a file here; what a
// user reruns in a second (one `infer`) does not need it, a batch that resumes from the
// files it finds does.
enum class Sync { kToDisk, kNone };

// Writes text to `path` atomically: a temporary file in the same folder, then rename.
// On failure nothing is left at `path` (or the old file is untouched); throws
// std::runtime_error naming the path.
void write_text_atomic(const std::string& path, const std::string& text, Sync sync = Sync::kToDisk);
// Several files as one step: every text is written to a temporary file beside its path
// first, and only when all are written are they renamed into place. A failure while
// writing leaves every path as it was (a file that existed before keeps its content);
// throws std::runtime_error naming the path.
void write_texts_atomic(const std::vector<std::pair<std::string, std::string>>& files,
                        Sync sync = Sync::kToDisk);
// The document as text: two-space indentation with arrays of numbers on one line.
std::string scene_to_text(const Scene& scene);
void write_scene_file(const std::string& path, const Scene& scene, Sync sync = Sync::kToDisk);

}  // namespace holistic
