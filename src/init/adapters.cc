#include "init/adapters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "init/adapters_internal.h"
#include "scene/categories.h"
#include "scene/io_internal.h"

namespace holistic {

namespace fs = std::filesystem;
using nlohmann::json;

namespace adapter_detail {

constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{256} << 20;

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a folder, expected a file");
  if (fs::file_size(path, ec) > kMaxInputBytes) throw InputError(path, "", "larger than 256 MiB; refused");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json read_json_file(const std::string& path) { return io_detail::parse_json_text(read_text_file(path), path); }

double number_at(const json& v, const std::string& file, const std::string& path) {
  if (!v.is_number()) throw InputError(file, path, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(file, path, "number is not finite");
  return x;
}

void Gathered::add_human(Human h, const std::string& file, const std::string& path) {
  if (humans.size() >= static_cast<std::size_t>(kMaxSceneHumans))
    throw InputError(file, path,
                     "more than " + std::to_string(kMaxSceneHumans) + " people; a scene holds at most " +
                         std::to_string(kMaxSceneHumans));
  humans.push_back(std::move(h));
}

void Gathered::set_size(int w, int h, const std::string& from) {
  if (width > 0 && (w != width || h != height)) {
    warn("image size " + std::to_string(w) + "x" + std::to_string(h) + " from " + from + " differs from " +
         std::to_string(width) + "x" + std::to_string(height) + " from " + size_source + "; keeping the latter");
    return;
  }
  if (width > 0) return;
  width = w;
  height = h;
  size_source = from;
}

void Gathered::add_object(const std::string& class_name, Rect2 box, double score, const std::string& file,
                          const std::string& path) {
  const std::string where = file + ": " + path;
  if (!(box.x2 > box.x1 && box.y2 > box.y1)) {
    warn(where + ": empty box [" + std::to_string(box.x1) + ", " + std::to_string(box.y1) + ", " +
         std::to_string(box.x2) + ", " + std::to_string(box.y2) + "]; skipped");
    return;
  }
  if (objects.size() >= static_cast<std::size_t>(kMaxSceneObjects))
    throw InputError(file, path,
                     "more than " + std::to_string(kMaxSceneObjects) + " objects; a scene holds at most " +
                         std::to_string(kMaxSceneObjects));
  bool known = false;
  Object o;
  o.label = canonical_label(class_name, &known);
  if (!known && is_structure_label(o.label) && !keep_structure) {
    warn(where + ": \"" + class_name + "\" is room structure or unlabelled, not an object; left out (--keep-structure keeps it)");
    return;
  }
  if (!known && (o.label == "person" || o.label == "people")) {
    warn(where + ": a \"" + class_name + "\" box is a person, not furniture: people come from keypoints; left out");
    return;
  }
  if (!known) warn(where + ": unknown category \"" + class_name + "\"; kept with the generic prior");
  o.detector_label = class_name;
  o.box = box;
  o.score = std::clamp(score, 0.0, 1.0);
  objects.push_back(o);
}

}  // namespace adapter_detail

using adapter_detail::Gathered;

namespace {

std::uint32_t be16(const unsigned char* p) { return (p[0] << 8) | p[1]; }
std::uint32_t be32(const unsigned char* p) { return (std::uint32_t(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }

// The EXIF orientation (1..8) in an APP1 segment's payload; 1 when it is not EXIF or
// holds no valid orientation tag. Every offset is checked against the payload.
int exif_orientation(const std::vector<unsigned char>& p) {
  static const unsigned char kExif[6] = {'E', 'x', 'i', 'f', 0, 0};
  if (p.size() < 14 || !std::equal(kExif, kExif + 6, p.begin())) return 1;
  const unsigned char* t = p.data() + 6;
  const std::size_t n = p.size() - 6;
  bool le;
  if (t[0] == 'I' && t[1] == 'I')
    le = true;
  else if (t[0] == 'M' && t[1] == 'M')
    le = false;
  else
    return 1;
  auto u16 = [&](std::size_t o) -> std::uint32_t { return le ? t[o] | (t[o + 1] << 8) : (t[o] << 8) | t[o + 1]; };
  auto u32 = [&](std::size_t o) -> std::uint32_t {
    return le ? u16(o) | (u16(o + 2) << 16) : (u16(o) << 16) | u16(o + 2);
  };
  if (u16(2) != 42) return 1;
  const std::uint32_t ifd = u32(4);
  if (ifd > n || n - ifd < 2) return 1;
  const std::uint32_t count = u16(ifd);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t e = ifd + 2 + 12 * std::size_t(i);
    if (e + 12 > n) return 1;
    if (u16(e) == 0x0112) {
      const std::uint32_t v = u16(e + 8);
      return v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
    }
  }
  return 1;
}

// JPEG: the frame header (SOFn) holds height then width; an EXIF orientation of 5 to 8
// (a quarter turn) swaps them, as the upright image the detectors and OpenCV's reader
// see has them swapped.
bool jpeg_size(std::istream& in, int* w, int* h) {
  unsigned char b[8];
  int orientation = 1;
  in.seekg(2);
  while (in.read(reinterpret_cast<char*>(b), 2)) {
    if (b[0] != 0xFF) return false;
    const unsigned char m = b[1];
    if (m == 0xFF) {  // fill byte
      in.seekg(-1, std::ios::cur);
      continue;
    }
    if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // no length
    if (!in.read(reinterpret_cast<char*>(b), 2)) return false;
    const std::uint32_t len = be16(b);
    if (len < 2) return false;
    const bool sof = (m >= 0xC0 && m <= 0xCF) && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) {
      if (!in.read(reinterpret_cast<char*>(b), 5)) return false;
      *h = static_cast<int>(be16(b + 1));
      *w = static_cast<int>(be16(b + 3));
      if (orientation >= 5) std::swap(*w, *h);
      return *w > 0 && *h > 0;  // 16 bits: within kMaxImageSide
    }
    if (m == 0xE1 && orientation == 1) {  // APP1: EXIF (its first one counts)
      std::vector<unsigned char> payload(len - 2);
      if (!in.read(reinterpret_cast<char*>(payload.data()), static_cast<std::streamsize>(payload.size())))
        return false;
      orientation = exif_orientation(payload);
      continue;
    }
    in.seekg(len - 2, std::ios::cur);
  }
  return false;
}

}  // namespace

namespace {
ImageSizeReader image_size_fallback = nullptr;
}  // namespace

void set_image_size_fallback(ImageSizeReader reader) { image_size_fallback = reader; }

bool read_image_size(const std::string& path, int* w, int* h, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = "cannot open the image";
    return false;
  }
  unsigned char b[26] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  if (b[0] == 0xFF && b[1] == 0xD8) {
    in.clear();
    if (jpeg_size(in, w, h)) return true;
  } else if (b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') {
    const std::uint32_t pw = be32(b + 16), ph = be32(b + 20);
    if (pw > 0 && ph > 0 && pw <= kMaxImageSide && ph <= kMaxImageSide) {
      *w = static_cast<int>(pw);
      *h = static_cast<int>(ph);
      return true;
    }
  }
  if (image_size_fallback && image_size_fallback(path, w, h)) return true;
  if (error)
    *error = "cannot read the image size (JPEG and PNG are understood, and BMP, PGM and PPM where the image "
             "module is; convert others to PNG or JPEG)";
  return false;
}

Mat3 default_intrinsics(int width, int height, double fov_deg) {
  const double f = std::max(width, height) / (2.0 * std::tan(0.5 * fov_deg * M_PI / 180.0));
  Mat3 K;
  K << f, 0, 0.5 * width, 0, f, 0.5 * height, 0, 0, 1;
  return K;
}

Mat3 read_matrix_text(const std::string& path) { return parse_matrix_text(adapter_detail::read_text_file(path), path); }

Mat3 parse_matrix_text(std::string text, const std::string& path) {
  for (char& c : text)
    if (c == ',' || c == '[' || c == ']' || c == ';') c = ' ';
  std::istringstream ss(text);
  std::vector<double> v;
  std::string tok;
  while (ss >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
      throw InputError(path, "", "\"" + tok + "\" is not a number (expected 9 numbers, a 3x3 matrix)");
    v.push_back(x);
  }
  if (v.size() != 9) throw InputError(path, "", "expected 9 numbers (a 3x3 matrix), got " + std::to_string(v.size()));
  Mat3 m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = v[i];
  return m;
}

bool is_structure_label(const std::string& label) {
  static const char* const kStructure[] = {"void", "otherstructure", "other_structure", "wall", "walls",
                                           "floor", "ceiling", "unlabeled", "unlabelled"};
  for (const char* s : kStructure)
    if (label == s) return true;
  return false;
}

std::string canonical_label(const std::string& name, bool* known) {
  const CategoryTable& table = CategoryTable::builtin();
  const int c = table.find(name);
  *known = table.known(name);
  if (*known) return table[c].name;
  std::string out;
  for (char ch : name) {
    if (ch == ' ' || ch == '-') ch = '_';
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  while (!out.empty() && out.front() == '_') out.erase(out.begin());
  return out.empty() ? "unknown" : out;
}

bool ImportOptions::validate(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (total3d_dir.empty() && detections_json.empty() && openpose_json.empty() && coco_json.empty() &&
      sunrgbd_label.empty())
    return fail("nothing to import: give a Total3D folder, detections, OpenPose, COCO or SUN RGB-D files");
  if (sunrgbd_label.empty() != sunrgbd_calib.empty() && !sunrgbd_label.empty())
    return fail("a SUN RGB-D label file needs its calib file (--sunrgbd-calib)");
  if (!(min_score >= 0 && min_score <= 1)) return fail("min_score must be in [0, 1]");
  if ((width > 0) != (height > 0) || width < 0 || height < 0) return fail("give both width and height, positive");
  if (width > kMaxImageSide || height > kMaxImageSide)
    return fail("the image size is at most " + std::to_string(kMaxImageSide) + " pixels a side");
  if (!(default_fov_deg > 1 && default_fov_deg < 179)) return fail("default_fov_deg must be in (1, 179)");
  return true;
}

namespace {

void check_K(const Mat3& K, const std::string& file) {
  auto zero = [](double x) { return std::abs(x) <= 1e-9; };
  if (!(K(0, 0) > 0 && K(1, 1) > 0)) throw InputError(file, "", "fx and fy must be positive");
  if (!(zero(K(0, 1)) && zero(K(1, 0)) && zero(K(2, 0)) && zero(K(2, 1)) && zero(K(2, 2) - 1)))
    throw InputError(file, "", "expected the form [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
}

}  // namespace

namespace adapter_detail {

void parse_detections_text(const std::string& text, const std::string& path, Gathered* g) {
  const json doc = io_detail::parse_json_text(text, path);
  if (!doc.is_array()) throw InputError(path, "", "expected a list of {\"bbox\": [x1, y1, x2, y2], \"class\": name}");
  for (size_t i = 0; i < doc.size(); ++i) {
    const std::string p = "/" + std::to_string(i);
    const json& e = doc[i];
    if (!e.is_object()) throw InputError(path, p, "expected an object");
    if (!e.contains("bbox")) throw InputError(path, p + "/bbox", "missing required field");
    if (!e.contains("class")) throw InputError(path, p + "/class", "missing required field");
    const json& b = e["bbox"];
    if (!b.is_array() || b.size() != 4) throw InputError(path, p + "/bbox", "expected [x1, y1, x2, y2]");
    if (!e["class"].is_string()) throw InputError(path, p + "/class", "expected a string");
    double v[4];
    for (int k = 0; k < 4; ++k) v[k] = adapter_detail::number_at(b[k], path, p + "/bbox/" + std::to_string(k));
    double score = 1.0;
    if (e.contains("score")) score = adapter_detail::number_at(e["score"], path, p + "/score");
    g->add_object(e["class"].get<std::string>(), Rect2{v[0], v[1], v[2], v[3]}, score, path, p);
  }
  g->source(path + ": " + std::to_string(doc.size()) + " detections");
}

void parse_openpose_text(const std::string& text, const std::string& path, double min_score, Gathered* g) {
  const json doc = io_detail::parse_json_text(text, path);
  if (!doc.is_object() || !doc.contains("people") || !doc["people"].is_array())
    throw InputError(path, "/people", "expected OpenPose output: {\"people\": [{\"pose_keypoints_2d\": [...]}]}");
  const json& people = doc["people"];
  int kept = 0;
  for (size_t i = 0; i < people.size(); ++i) {
    const std::string p = "/people/" + std::to_string(i);
    const json& e = people[i];
    const char* key = e.contains("pose_keypoints_2d") ? "pose_keypoints_2d" : "pose_keypoints";
    if (!e.is_object() || !e.contains(key) || !e[key].is_array())
      throw InputError(path, p + "/pose_keypoints_2d", "missing required field");
    const json& k = e[key];
    Gathered::Human h;
    if (k.size() == 18 * 3) h.layout = KeypointLayout::kOpenpose18;
    else if (k.size() == 25 * 3) h.layout = KeypointLayout::kBody25;
    else
      throw InputError(path, p + "/" + key, "expected 54 (COCO-18) or 75 (BODY_25) numbers, got " + std::to_string(k.size()));
    double sum = 0;
    int seen = 0;
    for (size_t j = 0; j < k.size(); j += 3) {
      const std::string q = p + "/" + key + "/";
      Vec3 pt(adapter_detail::number_at(k[j], path, q + std::to_string(j)),
              adapter_detail::number_at(k[j + 1], path, q + std::to_string(j + 1)),
              std::clamp(adapter_detail::number_at(k[j + 2], path, q + std::to_string(j + 2)), 0.0, 1.0));
      if (pt.z() > 0) {
        sum += pt.z();
        ++seen;
      }
      h.points.push_back(pt);
    }
    if (seen < 2 || sum / seen < min_score) {
      g->warn(path + ": " + p + ": " + std::to_string(seen) + " keypoints, mean confidence below " +
              std::to_string(min_score) + "; skipped");
      continue;
    }
    g->add_human(std::move(h), path, p);
    ++kept;
  }
  g->source(path + ": " + std::to_string(kept) + " people (OpenPose)");
}

}  // namespace adapter_detail

namespace {

void read_detections(const std::string& path, Gathered* g) {
  adapter_detail::parse_detections_text(adapter_detail::read_text_file(path), path, g);
}

void read_openpose(const std::string& path, double min_score, Gathered* g) {
  adapter_detail::parse_openpose_text(adapter_detail::read_text_file(path), path, min_score, g);
}

void read_total3d(const std::string& dir, Gathered* g) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a folder (a Total3D-style input is a folder)");
  const fs::path d(dir);
  if (!fs::exists(d / "detections.json", ec))
    throw InputError((d / "detections.json").string(), "", "no such file (a Total3D-style folder has img.jpg, cam_K.txt, detections.json)");
  if (fs::exists(d / "cam_K.txt", ec) && !g->K) {
    g->K = read_matrix_text((d / "cam_K.txt").string());
    g->K_source = (d / "cam_K.txt").string();
    check_K(*g->K, g->K_source);
  }
  if (fs::exists(d / "img.jpg", ec) && g->image_path.empty()) g->image_path = (d / "img.jpg").string();
  read_detections((d / "detections.json").string(), g);
}

}  // namespace

Scene import_observations(const ImportOptions& o, const std::string& output_dir, ImportReport* report) {
  std::string why;
  if (!o.validate(&why)) throw InputError("options", "", why);
  Gathered g;
  g.report = report;
  g.keep_structure = o.keep_structure;
  if (!o.intrinsics_file.empty()) {
    g.K = read_matrix_text(o.intrinsics_file);
    g.K_source = o.intrinsics_file;
    check_K(*g.K, o.intrinsics_file);
  }
  if (!o.image.empty()) g.image_path = o.image;
  if (!o.total3d_dir.empty()) read_total3d(o.total3d_dir, &g);
  if (!o.detections_json.empty()) read_detections(o.detections_json, &g);
  if (!o.sunrgbd_label.empty()) adapter_detail::read_sunrgbd(o, &g);
  if (!o.coco_json.empty()) adapter_detail::read_coco(o, &g);
  if (!o.openpose_json.empty()) read_openpose(o.openpose_json, o.min_score, &g);

  if (!g.image_path.empty()) {
    int w = 0, h = 0;
    std::string err;
    if (!read_image_size(g.image_path, &w, &h, &err)) throw InputError(g.image_path, "", err);
    g.set_size(w, h, g.image_path);
  }
  if (o.width > 0) g.set_size(o.width, o.height, "--size");
  if (g.width <= 0) {
    const std::string first = !o.total3d_dir.empty()       ? o.total3d_dir
                              : !o.detections_json.empty() ? o.detections_json
                              : !o.coco_json.empty()       ? o.coco_json
                                                           : o.openpose_json;
    throw InputError(first, "", "the image size is unknown: give the image file (--image) or --size WxH");
  }
  Scene s;
  s.image = ImageInfo{"", g.width, g.height};
  if (!g.image_path.empty()) {
    std::error_code ec;
    const fs::path base = fs::absolute(output_dir.empty() ? fs::path(".") : fs::path(output_dir), ec);
    const fs::path rel = fs::proximate(fs::absolute(g.image_path, ec), base, ec);
    s.image->path = rel.generic_string();
  }
  if (g.K) {
    s.camera.K = *g.K;
  } else {
    s.camera.K = default_intrinsics(g.width, g.height, o.default_fov_deg);
    char text[200];
    std::snprintf(text, sizeof text,
                  "no intrinsics: assumed K with f = %.1f px (a %g degree field of view across the longer "
                  "side), principal point at the centre",
                  s.camera.K(0, 0), o.default_fov_deg);
    g.warn(text);
  }
  if (g.rotation) {
    s.camera.cam_from_world = *g.rotation;
    s.has_rotation = true;
  }
  json doc = {{"format", kSceneFormat}};
  json objects = json::array(), humans = json::array();
  for (size_t i = 0; i < g.objects.size(); ++i) {
    const auto& go = g.objects[i];
    SceneObject obj;
    obj.id = "o" + std::to_string(i + 1);
    obj.label = go.label;
    obj.category = CategoryTable::builtin().find(go.label);
    obj.bbox2d = go.box;
    obj.score = go.score;
    json e = {{"id", obj.id}};
    if (go.detector_label != go.label) e["detector_label"] = go.detector_label;
    objects.push_back(e);
    s.objects.push_back(obj);
  }
  for (size_t j = 0; j < g.humans.size(); ++j) {
    SceneHuman h;
    h.id = "h" + std::to_string(j + 1);
    h.keypoint_layout = g.humans[j].layout;
    h.keypoints_raw = g.humans[j].points;
    h.keypoints = map_keypoints(*h.keypoint_layout, h.keypoints_raw);
    s.humans.push_back(h);
  }
  if (!objects.empty()) doc["objects"] = objects;
  s.document = doc;
  if (report) {
    report->sources.push_back("image " + std::to_string(g.width) + "x" + std::to_string(g.height) + " from " + g.size_source);
    report->sources.push_back("K from " + (g.K ? g.K_source : std::string("the default field of view")));
  }
  return s;
}

InputKind detect_input_kind(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return fs::exists(fs::path(path) / "detections.json", ec) ? InputKind::kTotal3dFolder : InputKind::kUnknown;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".jpg" || ext == ".jpeg" || ext == ".png") return InputKind::kImage;
  if (ext == ".txt") {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::istringstream ss(line);
    std::string first;
    int n = 0;
    for (std::string t; ss >> t; ++n)
      if (n == 0) first = t;
    const bool word = !first.empty() && std::isalpha(static_cast<unsigned char>(first[0]));
    return word && n >= 13 ? InputKind::kSunrgbdLabel : InputKind::kUnknown;
  }
  json doc;
  try {
    doc = adapter_detail::read_json_file(path);
  } catch (const InputError&) {
    return InputKind::kUnknown;
  }
  if (doc.is_object()) {
    if (doc.contains("format")) return InputKind::kScene;
    if (doc.contains("people")) return InputKind::kOpenpose;
    if (doc.contains("annotations")) return InputKind::kCoco;
  } else if (doc.is_array() && !doc.empty() && doc[0].is_object()) {
    if (doc[0].contains("category_id")) return InputKind::kCoco;
    if (doc[0].contains("bbox") && doc[0].contains("class")) return InputKind::kTotal3dDetections;
  }
  return InputKind::kUnknown;
}

const char* input_kind_name(InputKind k) {
  switch (k) {
    case InputKind::kScene: return "scene document";
    case InputKind::kTotal3dFolder: return "Total3D-style folder";
    case InputKind::kTotal3dDetections: return "Total3D-style detections";
    case InputKind::kOpenpose: return "OpenPose JSON";
    case InputKind::kCoco: return "COCO JSON";
    case InputKind::kSunrgbdLabel: return "SUN RGB-D label";
    case InputKind::kImage: return "photo";
    default: return "unknown";
  }
}

}  // namespace holistic
