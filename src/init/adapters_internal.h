// Shared by the adapters (adapters.cc, adapters_datasets.cc). Not a public interface.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "init/adapters.h"

namespace holistic::adapter_detail {

// What the sources found, before it becomes a scene.
struct Gathered {
  std::optional<Mat3> K;
  std::string K_source;
  std::optional<Mat3> rotation;  // cam_from_world, when a source gives it
  int width = 0, height = 0;
  std::string size_source;
  std::string image_path;        // an image file that belongs to the observations
  struct Object {
    std::string label, detector_label;
    Rect2 box;
    double score = 1.0;
  };
  struct Human {
    KeypointLayout layout;
    std::vector<Vec3> points;  // [u, v, score]
  };
  std::vector<Object> objects;
  std::vector<Human> humans;
  ImportReport* report = nullptr;
  bool keep_structure = false;  // ImportOptions::keep_structure

  // Adds a detection (warns and skips a degenerate box); `file` and `path` (a JSON path
  // or a line) name where it came from. Past kMaxSceneObjects objects or
  // kMaxSceneHumans people (scene/scene.h) these throw InputError.
  void add_object(const std::string& class_name, Rect2 box, double score, const std::string& file,
                  const std::string& path);
  void add_human(Human h, const std::string& file, const std::string& path);

  void warn(const std::string& w) {
    if (report) report->warnings.push_back(w);
  }
  void source(const std::string& s) {
    if (report) report->sources.push_back(s);
  }
  void set_size(int w, int h, const std::string& from);
};

std::string read_text_file(const std::string& path);
nlohmann::json read_json_file(const std::string& path);
// A number at json[key] (or json itself when key is null), else InputError.
double number_at(const nlohmann::json& v, const std::string& file, const std::string& path);

void read_coco(const ImportOptions& o, Gathered* g);
void read_sunrgbd(const ImportOptions& o, Gathered* g);

// The readers on text already read (the fuzz targets call these); `file` names the
// source in messages. COCO takes its file name from o.coco_json.
void parse_detections_text(const std::string& text, const std::string& file, Gathered* g);
void parse_openpose_text(const std::string& text, const std::string& file, double min_score, Gathered* g);
void parse_coco_text(const std::string& text, const ImportOptions& o, Gathered* g);
void parse_sunrgbd_calib_text(const std::string& text, const std::string& file, Mat3* rtilt, Mat3* K);

// One line of a SUN RGB-D label file.
struct SunLabel {
  std::string cls;
  Rect2 box;
  Vec3 center, half;  // half: w (across the heading), l (along it), h
  double heading_x = 1, heading_y = 0;
};
std::vector<SunLabel> read_sun_labels(const std::string& path);
std::vector<SunLabel> parse_sun_labels_text(const std::string& text, const std::string& file);

// SUN RGB-D calib: Rtilt and K, each stored column-major on its own line.
void read_sunrgbd_calib(const std::string& path, Mat3* rtilt, Mat3* K);

}  // namespace holistic::adapter_detail
