// The dataset adapters: COCO (results and ground truth) and SUN RGB-D (votenet-style
// calib and label files).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "geometry/camera.h"
#include "init/adapters_internal.h"
#include "scene/categories.h"
#include "scene/io_internal.h"

namespace holistic {
namespace adapter_detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// COCO's 80 categories by id (the ids skip numbers; results files carry only ids).
const std::map<int, const char*>& coco_names() {
  static const std::map<int, const char*> names = {
      {1, "person"}, {2, "bicycle"}, {3, "car"}, {4, "motorcycle"}, {5, "airplane"}, {6, "bus"},
      {7, "train"}, {8, "truck"}, {9, "boat"}, {10, "traffic light"}, {11, "fire hydrant"},
      {13, "stop sign"}, {14, "parking meter"}, {15, "bench"}, {16, "bird"}, {17, "cat"}, {18, "dog"},
      {19, "horse"}, {20, "sheep"}, {21, "cow"}, {22, "elephant"}, {23, "bear"}, {24, "zebra"},
      {25, "giraffe"}, {27, "backpack"}, {28, "umbrella"}, {31, "handbag"}, {32, "tie"},
      {33, "suitcase"}, {34, "frisbee"}, {35, "skis"}, {36, "snowboard"}, {37, "sports ball"},
      {38, "kite"}, {39, "baseball bat"}, {40, "baseball glove"}, {41, "skateboard"},
      {42, "surfboard"}, {43, "tennis racket"}, {44, "bottle"}, {46, "wine glass"}, {47, "cup"},
      {48, "fork"}, {49, "knife"}, {50, "spoon"}, {51, "bowl"}, {52, "banana"}, {53, "apple"},
      {54, "sandwich"}, {55, "orange"}, {56, "broccoli"}, {57, "carrot"}, {58, "hot dog"},
      {59, "pizza"}, {60, "donut"}, {61, "cake"}, {62, "chair"}, {63, "couch"},
      {64, "potted plant"}, {65, "bed"}, {67, "dining table"}, {70, "toilet"}, {72, "tv"},
      {73, "laptop"}, {74, "mouse"}, {75, "remote"}, {76, "keyboard"}, {77, "cell phone"},
      {78, "microwave"}, {79, "oven"}, {80, "toaster"}, {81, "sink"}, {82, "refrigerator"},
      {84, "book"}, {85, "clock"}, {86, "vase"}, {87, "scissors"}, {88, "teddy bear"},
      {89, "hair drier"}, {90, "toothbrush"}};
  return names;
}

// A whole number (10 or 10.0, not 10.7) within [lo, hi]; checked before converting, as
// a float outside the target's range has no defined conversion.
long long integer_at(const json& v, const std::string& file, const std::string& path,
                     long long lo = -(1LL << 53), long long hi = 1LL << 53) {
  auto range = [&] {
    return "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + v.dump();
  };
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) throw InputError(file, path, range());
    return static_cast<long long>(v.get<std::uint64_t>());
  }
  if (v.is_number_integer()) {
    const long long x = v.get<long long>();
    if (x < lo || x > hi) throw InputError(file, path, range());
    return x;
  }
  const double x = number_at(v, file, path);
  if (x != std::floor(x)) throw InputError(file, path, "expected a whole number, got " + v.dump());
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi)) throw InputError(file, path, range());
  return static_cast<long long>(x);
}

constexpr long long kMaxId = std::numeric_limits<int>::max();

// The image of a multi-image file: the one asked for, the one named like --image, or
// the only one.
long long pick_image(const std::set<long long>& ids, const std::map<long long, std::string>& names,
                     const ImportOptions& o, const std::string& file) {
  if (o.coco_image_id) {
    if (!ids.count(*o.coco_image_id))
      throw InputError(file, "", "no entries for image_id " + std::to_string(*o.coco_image_id));
    return *o.coco_image_id;
  }
  if (!o.image.empty()) {
    const std::string base = fs::path(o.image).filename().string();
    for (const auto& [id, name] : names)
      if (fs::path(name).filename().string() == base) return id;
  }
  if (ids.size() == 1) return *ids.begin();
  std::string list;
  int n = 0;
  for (long long id : ids) list += (n++ ? ", " : "") + std::to_string(id);
  throw InputError(file, "", "entries for " + std::to_string(ids.size()) + " images (" + list +
                                 "): choose one with --coco-image-id");
}

}  // namespace

void read_coco(const ImportOptions& o, Gathered* g) { parse_coco_text(read_text_file(o.coco_json), o, g); }

void parse_coco_text(const std::string& text, const ImportOptions& o, Gathered* g) {
  const std::string& file = o.coco_json;
  const json doc = io_detail::parse_json_text(text, file);
  const bool gt = doc.is_object() && doc.contains("annotations");
  if (!gt && !doc.is_array())
    throw InputError(file, "", "expected COCO results (a list) or a COCO annotation file (with \"annotations\")");
  const json& list = gt ? doc["annotations"] : doc;
  const std::string base = gt ? "/annotations/" : "/";
  if (!list.is_array()) throw InputError(file, "/annotations", "expected a list");
  std::map<int, std::string> names;
  for (const auto& [id, n] : coco_names()) names[id] = n;
  std::map<long long, std::string> files;
  std::map<long long, std::pair<int, int>> sizes;
  if (gt && doc.contains("categories") && doc["categories"].is_array())
    for (std::size_t i = 0; i < doc["categories"].size(); ++i) {
      const json& c = doc["categories"][i];
      const std::string p = "/categories/" + std::to_string(i);
      if (c.is_object() && c.contains("id") && c.contains("name") && c["name"].is_string() && c["id"].is_number())
        names[static_cast<int>(integer_at(c["id"], file, p + "/id", -kMaxId, kMaxId))] = c["name"].get<std::string>();
    }
  if (gt && doc.contains("images") && doc["images"].is_array())
    for (std::size_t i = 0; i < doc["images"].size(); ++i) {
      const json& im = doc["images"][i];
      const std::string p = "/images/" + std::to_string(i);
      if (im.is_object() && im.contains("id") && im["id"].is_number()) {
        const long long id = integer_at(im["id"], file, p + "/id");
        if (im.contains("file_name") && im["file_name"].is_string()) files[id] = im["file_name"].get<std::string>();
        if (im.contains("width") && im.contains("height") && im["width"].is_number() && im["height"].is_number())
          sizes[id] = {static_cast<int>(integer_at(im["width"], file, p + "/width", 1, kMaxImageSide)),
                       static_cast<int>(integer_at(im["height"], file, p + "/height", 1, kMaxImageSide))};
      }
    }
  std::set<long long> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& e = list[i];
    const std::string p = base + std::to_string(i);
    if (!e.is_object() || !e.contains("image_id")) throw InputError(file, p + "/image_id", "missing required field");
    ids.insert(integer_at(e["image_id"], file, p + "/image_id"));
  }
  if (ids.empty()) {
    g->source(file + ": no entries");
    return;
  }
  const long long image_id = pick_image(ids, files, o, file);
  if (sizes.count(image_id)) g->set_size(sizes[image_id].first, sizes[image_id].second, file + " (image " + std::to_string(image_id) + ")");
  int people = 0, objects = 0, boxes_only = 0, low = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& e = list[i];
    const std::string p = base + std::to_string(i);
    if (integer_at(e["image_id"], file, p + "/image_id") != image_id) continue;
    if (e.contains("iscrowd") && e["iscrowd"].is_number() && e["iscrowd"].get<double>() != 0) continue;
    const double score = e.contains("score") ? number_at(e["score"], file, p + "/score") : 1.0;
    if (score < o.min_score) {
      ++low;
      continue;
    }
    if (!e.contains("category_id")) throw InputError(file, p + "/category_id", "missing required field");
    const int cat = static_cast<int>(integer_at(e["category_id"], file, p + "/category_id", -kMaxId, kMaxId));
    const std::string name = names.count(cat) ? names[cat] : "coco_" + std::to_string(cat);
    if (name == "person") {
      if (!e.contains("keypoints") || !e["keypoints"].is_array() || e["keypoints"].empty()) {
        ++boxes_only;
        continue;
      }
      const json& k = e["keypoints"];
      if (k.size() != 51) throw InputError(file, p + "/keypoints", "expected 51 numbers (17 COCO keypoints), got " + std::to_string(k.size()));
      Gathered::Human h;
      h.layout = KeypointLayout::kCoco17;
      for (int j = 0; j < 17; ++j) {
        const std::string q = p + "/keypoints/";
        double s = number_at(k[3 * j + 2], file, q + std::to_string(3 * j + 2));
        // Ground truth flags visibility (0 unlabelled, 1 hidden, 2 seen); results give scores.
        if (gt) s = s >= 2 ? 1.0 : s >= 1 ? 0.5 : 0.0;
        h.points.push_back(Vec3(number_at(k[3 * j], file, q + std::to_string(3 * j)),
                                number_at(k[3 * j + 1], file, q + std::to_string(3 * j + 1)), std::clamp(s, 0.0, 1.0)));
      }
      g->add_human(std::move(h), file, p);
      ++people;
      continue;
    }
    if (!e.contains("bbox") || !e["bbox"].is_array() || e["bbox"].size() != 4)
      throw InputError(file, p + "/bbox", "expected [x, y, width, height]");
    double v[4];
    for (int k = 0; k < 4; ++k) v[k] = number_at(e["bbox"][k], file, p + "/bbox/" + std::to_string(k));
    g->add_object(name, Rect2{v[0], v[1], v[0] + v[2], v[1] + v[3]}, score, file, p);
    ++objects;
  }
  if (boxes_only) g->warn(file + ": " + std::to_string(boxes_only) + " person boxes without keypoints skipped (a person needs keypoints)");
  if (low) g->warn(file + ": " + std::to_string(low) + " entries below score " + std::to_string(o.min_score) + " dropped");
  g->source(file + ": image " + std::to_string(image_id) + ", " + std::to_string(people) + " people, " +
            std::to_string(objects) + " objects (COCO)");
}

void read_sunrgbd_calib(const std::string& path, Mat3* rtilt, Mat3* K) {
  parse_sunrgbd_calib_text(read_text_file(path), path, rtilt, K);
}

void parse_sunrgbd_calib_text(const std::string& text, const std::string& path, Mat3* rtilt, Mat3* K) {
  std::istringstream lines(text);
  std::string line;
  Mat3* out[2] = {rtilt, K};
  for (int m = 0; m < 2; ++m) {
    if (!std::getline(lines, line)) throw InputError(path, "line " + std::to_string(m + 1), "missing (expected Rtilt, then K)");
    std::istringstream ss(line);
    double v[9];
    for (int k = 0; k < 9; ++k)
      if (!(ss >> v[k]) || !std::isfinite(v[k]))
        throw InputError(path, "line " + std::to_string(m + 1), "expected 9 numbers");
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) (*out[m])(r, c) = v[3 * c + r];  // column-major
  }
  if (!is_rotation(*rtilt, 1e-3)) throw InputError(path, "line 1", "Rtilt is not a rotation");
  if (!((*K)(0, 0) > 0 && (*K)(1, 1) > 0)) throw InputError(path, "line 2", "fx and fy must be positive");
  // The image size may be taken as twice the principal point (read_sunrgbd).
  for (int i : {0, 1})
    if (!((*K)(i, 2) > 0 && (*K)(i, 2) <= kMaxImageSide / 2))
      throw InputError(path, "line 2", std::string(i ? "cy" : "cx") + " must be in (0, " +
                                           std::to_string(kMaxImageSide / 2) + "] pixels");
}

std::vector<SunLabel> read_sun_labels(const std::string& path) { return parse_sun_labels_text(read_text_file(path), path); }

std::vector<SunLabel> parse_sun_labels_text(const std::string& text, const std::string& path) {
  std::istringstream lines(text);
  std::vector<SunLabel> out;
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    SunLabel l;
    double v[12];
    ss >> l.cls;
    for (double& x : v)
      if (!(ss >> x) || !std::isfinite(x))
        throw InputError(path, "line " + std::to_string(n), "expected a class name and 12 numbers (2D box, centre, half sizes, heading)");
    l.box = Rect2{v[0], v[1], v[0] + v[2], v[1] + v[3]};
    l.center = Vec3(v[4], v[5], v[6]);
    l.half = Vec3(v[7], v[8], v[9]);
    l.heading_x = v[10];
    l.heading_y = v[11];
    if (out.size() >= static_cast<std::size_t>(kMaxSceneObjects))
      throw InputError(path, "line " + std::to_string(n),
                       "more than " + std::to_string(kMaxSceneObjects) + " objects; a scene holds at most " +
                           std::to_string(kMaxSceneObjects));
    out.push_back(l);
  }
  return out;
}

void read_sunrgbd(const ImportOptions& o, Gathered* g) {
  Mat3 rtilt, K;
  read_sunrgbd_calib(o.sunrgbd_calib, &rtilt, &K);
  if (!g->K) {
    g->K = K;
    g->K_source = o.sunrgbd_calib;
  }
  if (o.sunrgbd_rotation) g->rotation = level_cam_from_world() * rtilt.transpose();
  const std::vector<SunLabel> labels = read_sun_labels(o.sunrgbd_label);
  for (size_t i = 0; i < labels.size(); ++i)
    g->add_object(labels[i].cls, labels[i].box, 1.0, o.sunrgbd_label, "line " + std::to_string(i + 1));
  if (o.image.empty() && o.width <= 0) {
    // The samples' principal point sits at the image centre.
    g->set_size(static_cast<int>(std::lround(2 * K(0, 2))), static_cast<int>(std::lround(2 * K(1, 2))),
                o.sunrgbd_calib + " (twice the principal point)");
    g->warn("SUN RGB-D: no image given; assumed the image size is twice the principal point");
  }
  g->source(o.sunrgbd_label + ": " + std::to_string(labels.size()) + " objects (SUN RGB-D)");
}

}  // namespace adapter_detail

Scene import_sunrgbd_truth(const std::string& calib_path, const std::string& label_path, const ImportOptions& o) {
  Mat3 rtilt, K;
  adapter_detail::read_sunrgbd_calib(calib_path, &rtilt, &K);
  Mat3 R = level_cam_from_world() * rtilt.transpose();
  // The scene format has the camera heading along +y: turn the world about z so.
  const Vec3 heading = R.transpose() * Vec3::UnitZ();
  const double turn = std::atan2(heading.x(), heading.y());
  const double c = std::cos(turn), s = std::sin(turn);
  Mat3 Rz;
  Rz << c, -s, 0, s, c, 0, 0, 0, 1;
  Scene truth;
  truth.camera.K = K;
  truth.camera.cam_from_world = R * Rz.transpose();
  truth.has_rotation = true;
  int w = o.width, h = o.height;
  std::string err;
  if (!o.image.empty() && !read_image_size(o.image, &w, &h, &err)) throw InputError(o.image, "", err);
  if (w <= 0) {
    w = static_cast<int>(std::lround(2 * K(0, 2)));
    h = static_cast<int>(std::lround(2 * K(1, 2)));
  }
  truth.image = ImageInfo{"", w, h};
  const std::vector<adapter_detail::SunLabel> labels = adapter_detail::read_sun_labels(label_path);
  for (size_t i = 0; i < labels.size(); ++i) {
    const auto& l = labels[i];
    bool known = false;
    SceneObject obj;
    obj.id = "o" + std::to_string(i + 1);
    obj.label = canonical_label(l.cls, &known);
    obj.category = CategoryTable::builtin().find(obj.label);
    obj.bbox2d = l.box;
    YawBox b;
    b.center = Rz * l.center;
    b.size = Vec3(2 * l.half.y(), 2 * l.half.x(), 2 * l.half.z());  // along the heading first
    b.yaw = std::atan2(l.heading_y, l.heading_x) + turn;
    obj.box3d = b;
    truth.objects.push_back(obj);
  }
  truth.document = {{"format", kSceneFormat}};
  truth.meta["sunrgbd_yaw_rad"] = turn;
  return truth;
}

}  // namespace holistic
