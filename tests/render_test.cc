// holistic render: pixels of the pictures, the glb read back with tinygltf, the Khronos
// validator on it, and viewer.html in headless Chromium. The last two need npm packages
// and Debian's chromium, installed by `make web-deps` (never by a test); they skip with a
// message when those are missing.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tiny_gltf.h>

#include "inference/infer.h"
#include "render/gltf.h"
#include "render/image_io.h"
#include "render/lines.h"
#include "render/overlay.h"
#include "render/render.h"
#include "render/style.h"
#include "render/topdown.h"
#include "render/trace_plot.h"
#include "render/viewer.h"
#include "scene/categories.h"
#include "scene/io.h"
#include "shared_data.h"
#include "synth/builder.h"

namespace holistic::render {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/holistic-render-test-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    if (!std::getenv("HOLISTIC_KEEP_TEST_OUTPUT")) fs::remove_all(path, ec);
  }
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a shell command, returning its exit status and stdout.
int run(const std::string& command, std::string* out = nullptr) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::string text;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  const int status = ::pclose(pipe);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double colour_distance(const cv::Vec3b& p, const cv::Scalar& bgr) {
  return std::abs(p[0] - bgr[0]) + std::abs(p[1] - bgr[1]) + std::abs(p[2] - bgr[2]);
}

// The smallest colour distance to `bgr` in the 5x5 pixels around (u, v).
double nearest_colour(const cv::Mat& img, int u, int v, const cv::Scalar& bgr) {
  double best = 1e9;
  for (int dv = -2; dv <= 2; ++dv)
    for (int du = -2; du <= 2; ++du) {
      const int x = u + du, y = v + dv;
      if (x >= 0 && y >= 0 && x < img.cols && y < img.rows)
        best = std::min(best, colour_distance(img.at<cv::Vec3b>(y, x), bgr));
    }
  return best;
}

RenderRequest request(const fs::path& scene, const fs::path& out) {
  RenderRequest r;
  r.scene_path = scene.string();
  r.out_dir = out.string();
  return r;
}
RenderInputs inputs(const Scene* scene) {
  RenderInputs in;
  in.scene = scene;
  return in;
}

// One 1 m box 3 m in front of a level camera (f = 500 px, 640x480): its front face spans
// u 220..420, v 140..340 and its back face u 248.6..391.4, v 168.6..311.4.
Scene one_box_scene() {
  Scene s;
  s.image = ImageInfo{"", 640, 480};
  s.camera.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  s.camera.cam_from_world = level_cam_from_world();
  s.has_rotation = true;
  SceneObject o;
  o.id = "o1";
  o.label = "cabinet";
  o.category = CategoryTable::builtin().find("cabinet");
  YawBox b;
  b.center = Vec3(0, 3, 0);
  b.size = Vec3(1, 1, 1);
  o.box3d = b;
  s.objects.push_back(o);
  return s;
}

TEST(Overlay, BoxInFrontOfTheCameraLandsAtTheExpectedPixels) {
  const Scene s = one_box_scene();
  const cv::Mat img = render_overlay(s, cv::Mat());
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 480);
  const cv::Scalar colour = category_colour(s.objects[0].category).bgr();
  // Front face: left and right edges at mid-height, the bottom edge at mid-width.
  EXPECT_LT(nearest_colour(img, 220, 240, colour), 30);
  EXPECT_LT(nearest_colour(img, 420, 240, colour), 30);
  EXPECT_LT(nearest_colour(img, 320, 340, colour), 30);
  // Back face's right edge, and a back-to-front edge halfway (bottom right).
  EXPECT_LT(nearest_colour(img, 391, 240, colour), 30);
  EXPECT_LT(nearest_colour(img, 406, 326, colour), 30);
  // Well away from the box the canvas is untouched.
  const cv::Scalar canvas = neutral_canvas(cv::Size(1, 1)).at<cv::Vec3b>(0, 0);
  EXPECT_EQ(colour_distance(img.at<cv::Vec3b>(240, 100), canvas), 0);
  EXPECT_EQ(colour_distance(img.at<cv::Vec3b>(400, 540), canvas), 0);
  // Between the edges the box is tinted, not drawn over.
  const double inside = colour_distance(img.at<cv::Vec3b>(240, 320), canvas);
  EXPECT_GT(inside, 5);
  EXPECT_GT(colour_distance(img.at<cv::Vec3b>(240, 320), colour), 60);
}

TEST(Overlay, DrawsOnTheInputImage) {
  TempDir dir;
  Scene s = one_box_scene();
  s.image->path = "photo.png";
  cv::imwrite((dir.path / "photo.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 200, 30)));
  write_scene_file((dir.path / "scene.json").string(), s);
  const RenderReport r = render_to_folder(request(dir.path / "scene.json", dir.path / "out"));
  const cv::Mat img = cv::imread((dir.path / "out" / "overlay.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.at<cv::Vec3b>(240, 100), cv::Vec3b(10, 200, 30));
  EXPECT_LT(nearest_colour(img, 220, 240, category_colour(s.objects[0].category).bgr()), 30);
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("photo.png"), std::string::npos) << w;

  // A photo that cannot be read is a warning naming it, and the canvas stands in.
  s.image->path = "missing.jpg";
  write_scene_file((dir.path / "scene.json").string(), s);
  const RenderReport r2 = render_to_folder(request(dir.path / "scene.json", dir.path / "out"));
  bool named = false;
  for (const std::string& w : r2.warnings) named |= w.find("missing.jpg") != std::string::npos;
  EXPECT_TRUE(named);
}

// The detectors' boxes of classes without a category (meta.detect.left_out_boxes) are
// drawn dashed grey; malformed entries are skipped, not fatal.
TEST(Overlay, LeftOutDetectionsAreDrawnDashed) {
  Scene s = one_box_scene();
  s.meta["detect"]["left_out_boxes"] = nlohmann::json::array(
      {{{"class", "clock"}, {"bbox", {40, 40, 120, 100}}, {"score", 0.4}},
       {{"class", "bad"}, {"bbox", {50, 50, 10, 10}}},   // corners out of order
       {{"class", "bad"}, {"bbox", {1, 2, 3}}},          // three numbers
       {{"bbox", {1, 2, 3, 4}}},                          // no class
       "not an object"});
  const std::vector<LeftOutBox> boxes = left_out_boxes(s);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].label, "clock");
  EXPECT_EQ(boxes[0].box.x2, 120);
  const cv::Mat with = render_overlay(s, cv::Mat());
  s.meta.erase("detect");
  const cv::Mat without = render_overlay(s, cv::Mat());
  EXPECT_GT(nearest_colour(without, 80, 100, kLeftOutColour.bgr()), 30);
  // The bottom edge at y = 100, faint (blended), somewhere along its dashes; the caption
  // above the box.
  int changed = 0;
  for (int x = 40; x <= 120; ++x) changed += colour_distance(with.at<cv::Vec3b>(100, x), without.at<cv::Vec3b>(100, x)) > 10;
  EXPECT_GT(changed, 20);
  EXPECT_LT(changed, 81);  // dashed, not solid
  EXPECT_GT(cv::norm(with(cv::Rect(40, 20, 60, 18)), without(cv::Rect(40, 20, 60, 18))), 100);
}

TEST(Overlay, SegmentsCrossingTheNearPlaneAreClippedNotMirrored) {
  Camera cam;
  cam.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  // From 1 m behind the camera to 2 m in front, 0.8 m below it.
  Vec2 a, b;
  ASSERT_TRUE(project_segment(cam, Vec3(0, -1, -0.8), Vec3(0, 2, -0.8), &a, &b));
  EXPECT_NEAR(a.y(), 240 + 500 * 0.8 / Camera::kNearM, 1e-6);  // cut at z_cam = 0.05
  EXPECT_NEAR(b.y(), 240 + 500 * 0.8 / 2.0, 1e-6);
  EXPECT_FALSE(project_segment(cam, Vec3(0, -1, 0), Vec3(0.3, -2, 0), &a, &b));

  // A long box reaching behind the camera: its edges enter from the bottom of the picture
  // and stop at v = 440; mirrored corners would streak across the top half.
  Scene s = one_box_scene();
  s.objects[0].box3d->center = Vec3(0, 0.5, -1.0);
  s.objects[0].box3d->size = Vec3(0.4, 3, 0.4);
  const cv::Mat img = render_overlay(s, cv::Mat());
  const cv::Scalar canvas = neutral_canvas(cv::Size(1, 1)).at<cv::Vec3b>(0, 0);
  int touched_top = 0, touched_bottom = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      if (colour_distance(img.at<cv::Vec3b>(v, u), canvas) > 0) (v < 400 ? touched_top : touched_bottom)++;
  EXPECT_EQ(touched_top, 0);
  EXPECT_GT(touched_bottom, 100);
}

TEST(Topdown, MetreGridIsToScale) {
  const Scene s = make_office_scene({});
  const TopdownPicture t = render_topdown(s);
  const PlanMap& m = t.map;
  ASSERT_GE(m.px_per_m, 20);
  // Scan a row half a metre behind the camera (outside the room, no shapes there) for the
  // major grid lines: they sit exactly one metre apart and x = 0 is the camera's column.
  const int row = static_cast<int>(std::lround(m.to_px(Vec2(1.7, -0.45)).y()));
  std::vector<int> cols;
  for (int u = 0; u < t.image.cols; ++u)
    if (t.image.at<cv::Vec3b>(row, u) == cv::Vec3b(208, 206, 204)) cols.push_back(u);
  ASSERT_GE(cols.size(), 3u);
  for (size_t i = 1; i < cols.size(); ++i) EXPECT_EQ(cols[i] - cols[i - 1], m.px_per_m);
  EXPECT_NE(std::find(cols.begin(), cols.end(), m.origin_px.x), cols.end());
  // The mapping round-trips and the room's walls are drawn where the map puts them.
  EXPECT_NEAR((m.to_m(m.to_px(Vec2(1.25, 3.5))) - Vec2(1.25, 3.5)).norm(), 0, 1e-12);
  const ConvexPolygon room = s.layout->footprint();
  const Vec2 corner = m.to_px(room.v[0]);
  EXPECT_LT(nearest_colour(t.image, static_cast<int>(corner.x()), static_cast<int>(corner.y()), cv::Scalar(60, 60, 60)), 40);
}

// Reads a glb with tinygltf and gathers node count and the bounds of every mesh outside
// the camera node, through the node tree's translations.
struct ReadBack {
  int nodes = 0, cameras = 0;
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
};
void visit(const tinygltf::Model& m, int n, const Vec3& parent, ReadBack* r) {
  const tinygltf::Node& node = m.nodes[n];
  Vec3 at = parent;
  if (node.translation.size() == 3) at += Vec3(node.translation[0], node.translation[1], node.translation[2]);
  if (node.camera >= 0) return;  // the frustum is not part of the scene's extent
  if (node.mesh >= 0)
    for (const tinygltf::Primitive& p : m.meshes[node.mesh].primitives) {
      const tinygltf::Accessor& a = m.accessors[p.attributes.at("POSITION")];
      r->lo = r->lo.cwiseMin(at + Vec3(a.minValues[0], a.minValues[1], a.minValues[2]));
      r->hi = r->hi.cwiseMax(at + Vec3(a.maxValues[0], a.maxValues[1], a.maxValues[2]));
    }
  for (int c : node.children) visit(m, c, at, r);
}
ReadBack read_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned>(bytes.size()));
  EXPECT_TRUE(ok) << err;
  EXPECT_EQ(model.asset.version, "2.0");
  ReadBack r;
  r.nodes = static_cast<int>(model.nodes.size());
  r.cameras = static_cast<int>(model.cameras.size());
  for (int n : model.scenes.at(0).nodes) visit(model, n, Vec3::Zero(), &r);
  return r;
}

TEST(Glb, ReadsBackWithTheSameNodesAndBounds) {
  OfficeSceneOptions o;
  o.with_standing_person = true;
  const Scene s = make_office_scene(o);
  const Scene truth = perturb_scene(s, {});
  GlbSummary sum;
  const std::string glb = scene_to_glb(s, {&truth}, &sum);
  const ReadBack r = read_glb(glb);
  // root, layout, objects group, one per object, people group, person + 17 joints each,
  // camera, interactions, truth group with one node per truth object and person.
  const int expected = 1 + 1 + 1 + static_cast<int>(s.objects.size()) + 1 + 18 * static_cast<int>(s.humans.size()) +
                       1 + (s.hoi.empty() ? 0 : 1) + 1 + static_cast<int>(truth.objects.size() + truth.humans.size());
  EXPECT_EQ(r.nodes, expected);
  EXPECT_EQ(sum.nodes, expected);
  EXPECT_EQ(r.cameras, 1);
  // The extent computed straight from the scene, in glTF's y-up frame.
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  auto add = [&](const Vec3& w, double pad = 0) {
    const Vec3 g = gltf_from_world(w);
    lo = lo.cwiseMin(g - Vec3::Constant(pad));
    hi = hi.cwiseMax(g + Vec3::Constant(pad));
  };
  for (const Vec3& c : s.layout->corners()) add(c);
  for (const Scene* sc : {&s, &truth}) {
    for (const SceneObject& ob : sc->objects)
      for (const Vec3& c : ob.box3d->corners()) add(c);
    for (const SceneHuman& h : sc->humans)
      for (const Vec3& j : h.pose->joints_in_world()) add(j, sc == &s ? 0.035 : 0.0);
  }
  EXPECT_LT((r.lo - lo).cwiseAbs().maxCoeff(), 1e-4) << r.lo.transpose() << " vs " << lo.transpose();
  EXPECT_LT((r.hi - hi).cwiseAbs().maxCoeff(), 1e-4) << r.hi.transpose() << " vs " << hi.transpose();
  EXPECT_LT((sum.min - lo).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((sum.max - hi).cwiseAbs().maxCoeff(), 1e-4);
  // z up became y up: the floor is the lowest y of the estimate alone, and forward (+y)
  // is glTF's -z.
  const ReadBack alone = read_glb(scene_to_glb(s));
  EXPECT_NEAR(alone.lo.y(), s.layout->bottom_z(), 1e-4);
  EXPECT_NEAR(alone.lo.z(), -(s.layout->center.y() + 0.5 * s.layout->size.y()), 1e-4);
}

TEST(Ply, CountsMatchItsHeader) {
  const Scene s = make_random_scene(6, 1, 4);
  const std::string ply = scene_to_ply(s);
  std::istringstream in(ply);
  std::string line;
  long vertices = -1, faces = -1, body = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      std::sscanf(line.c_str(), "element vertex %ld", &vertices);
      std::sscanf(line.c_str(), "element face %ld", &faces);
      header = line != "end_header";
    } else {
      ++body;
    }
  }
  ASSERT_GT(vertices, 0);
  ASSERT_GT(faces, 0);
  EXPECT_EQ(body, vertices + faces);
}

TEST(Trace, ParsesInferTracesAndRejectsBadRows) {
  std::vector<TraceRow> rows(30);
  for (int i = 0; i < 30; ++i) {
    rows[i].phase = i < 20 ? 1 : 3;
    rows[i].iteration = i;
    rows[i].temperature = 1.0 / (i + 1);
    rows[i].total = 50.0 / (i + 1);
    for (int t = 0; t < kNumTerms; ++t) rows[i].terms[t] = t + 10.0 / (i + 1);
  }
  const Trace t = parse_trace_csv(trace_csv(rows), "trace.csv");
  ASSERT_EQ(t.rows.size(), 30u);
  ASSERT_EQ(t.terms.size(), static_cast<size_t>(kNumTerms));
  EXPECT_EQ(t.terms[0], std::string(term_name(0)));
  EXPECT_EQ(t.rows[25].phase, 3);
  EXPECT_NEAR(t.rows[4].total, 10.0, 1e-9);
  const cv::Mat img = render_trace(t, "trace.csv");
  EXPECT_GT(img.cols, 500);
  EXPECT_GT(img.rows, 300);

  try {
    parse_trace_csv("phase,iteration,temperature,total,support\n1,0,1,2,3\n1,1,1,nan,3\n", "bad.csv");
    FAIL() << "a NaN total was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.json_path(), "line 3");
  }
  EXPECT_THROW(parse_trace_csv("a,b\n1,2\n", "x.csv"), InputError);
  EXPECT_THROW(parse_trace_csv("phase,iteration,temperature,total\n1,2\n", "x.csv"), InputError);
}

TEST(RenderToFolder, WritesEveryOutputAndNothingOnBadInput) {
  TempDir dir;
  OfficeSceneOptions o;
  o.with_standing_person = true;
  const Scene s = make_office_scene(o);
  write_scene_file((dir.path / "scene.json").string(), s);
  write_scene_file((dir.path / "truth.json").string(), perturb_scene(s, {}));
  std::vector<TraceRow> rows(5);
  write_text_atomic((dir.path / "trace.csv").string(), trace_csv(rows));
  RenderRequest req = request(dir.path / "scene.json", dir.path / "out");
  req.truth_path = (dir.path / "truth.json").string();
  req.trace_path = (dir.path / "trace.csv").string();
  const RenderReport r = render_to_folder(req);
  for (const char* f : {"overlay.png", "topdown.png", "scene.glb", "scene.ply", "viewer.html", "trace.png"})
    EXPECT_TRUE(fs::is_regular_file(dir.path / "out" / f)) << f;
  EXPECT_FALSE(cv::imread((dir.path / "out" / "topdown.png").string()).empty());
  const std::string html = read_file(dir.path / "out" / "viewer.html");
  EXPECT_NE(html.find(base64(read_file(dir.path / "out" / "scene.glb")).substr(0, 76)), std::string::npos);

  // Without --trace, a trace named in the document's meta (relative to it) is plotted.
  Scene with_meta = s;
  with_meta.meta["trace"] = "trace.csv";
  write_scene_file((dir.path / "meta.json").string(), with_meta);
  const RenderReport rm = render_to_folder(request(dir.path / "meta.json", dir.path / "out_meta"));
  EXPECT_TRUE(fs::is_regular_file(dir.path / "out_meta" / "trace.png"));

  // A bad trace is an error naming it, found before anything is written.
  write_text_atomic((dir.path / "bad.csv").string(), "phase,iteration\n");
  req.out_dir = (dir.path / "out2").string();
  req.trace_path = (dir.path / "bad.csv").string();
  try {
    render_to_folder(req);
    FAIL() << "a bad trace was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir.path / "out2"));
  req.trace_path.clear();
  req.scene_path = (dir.path / "nope.json").string();
  EXPECT_THROW(render_to_folder(req), InputError);
}

// lines.png: only where init found a frame in the photo's lines, at the photo's size,
// with the gravity segments drawn red.
TEST(Lines, DrawnOnlyWhereInitFoundAFrame) {
  HOLISTIC_REQUIRE_SHARED();
  const auto dir = testing::shared_dir() / "data" / "sunrgbd-samples";
  const cv::Mat photo = cv::imread((dir / "image" / "000001.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  Scene scene;
  scene.image = ImageInfo{"000001.jpg", photo.cols, photo.rows};
  scene.camera.K << 529.5, 0, 365, 0, 529.5, 265, 0, 0, 1;
  scene.camera.cam_from_world = cam_from_world_from_pitch_roll(-7.1 * M_PI / 180, -11.6 * M_PI / 180);
  RenderInputs in;
  in.scene = &scene;
  in.image = photo;
  auto names = [&] {
    std::vector<std::string> n;
    for (const OutputFile& f : render_outputs(in)) n.push_back(f.name);
    return n;
  };
  auto has_lines = [&] {
    const std::vector<std::string> n = names();
    return std::find(n.begin(), n.end(), "lines.png") != n.end();
  };
  EXPECT_FALSE(has_lines());  // no lines in meta.init
  scene.meta["init"]["camera"]["lines"] = {{"found", false}, {"why", "test"}};
  EXPECT_FALSE(has_lines());
  scene.meta["init"]["camera"]["lines"] = {{"found", true}};
  const std::optional<cv::Mat> img = render_lines(scene, photo);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->size(), photo.size());
  EXPECT_TRUE(has_lines());
  // Red (gravity) pixels are there: BGR with red well above the others.
  int red = 0;
  for (int y = 0; y < img->rows; ++y)
    for (int x = 0; x < img->cols; ++x) {
      const cv::Vec3b p = img->at<cv::Vec3b>(y, x);
      red += p[2] > 180 && p[1] < 90 && p[0] < 90;
    }
  EXPECT_GT(red, 500);
  // Not the document's image: no picture.
  cv::Mat small;
  cv::resize(photo, small, cv::Size(photo.cols / 2, photo.rows / 2));
  EXPECT_FALSE(render_lines(scene, small));
  EXPECT_FALSE(render_lines(scene, cv::Mat()));
}

// Photos read with libpng and libjpeg as OpenCV's codecs read them (cv::imread,
// IMREAD_COLOR), pixel for pixel: the real JPEGs of ../shared, and PNGs of every kind
// OpenCV writes (grey, BGR, BGRA, 16-bit), its BMPs (8-bit palette, 24, 32 bits), PGM
// and PPM.
TEST(ImageIo, ReadsPngBmpAndNetpbmAsOpenCvDoes) {
  TempDir dir;
  cv::Mat bgr(37, 53, CV_8UC3), grey(37, 53, CV_8UC1), bgra(37, 53, CV_8UC4), deep(37, 53, CV_16UC3);
  cv::randu(bgr, 0, 256);
  cv::randu(grey, 0, 256);
  cv::randu(bgra, 0, 256);
  cv::randu(deep, 0, 65536);
  for (const auto& [name, img] :
       {std::pair{"bgr.png", bgr}, {"grey.png", grey}, {"bgra.png", bgra}, {"deep.png", deep}, {"bgr.bmp", bgr},
        {"grey.bmp", grey}, {"bgra.bmp", bgra}, {"bgr.ppm", bgr}, {"grey.pgm", grey}}) {
    const std::string path = (dir.path / name).string();
    ASSERT_TRUE(cv::imwrite(path, img));
    const cv::Mat want = cv::imread(path, cv::IMREAD_COLOR);
    const cv::Mat got = render::read_image_bgr(path);
    ASSERT_EQ(got.type(), CV_8UC3) << name;
    ASSERT_EQ(got.size(), want.size()) << name;
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << name;
    int w = 0, h = 0;
    ASSERT_TRUE(render::read_image_dimensions(path, &w, &h));
    EXPECT_EQ(w, 53);
    EXPECT_EQ(h, 37);
  }
  // Not an image, a truncated one, a missing file: empty, no exception.
  std::ofstream(dir.path / "text.png") << "not a picture";
  EXPECT_TRUE(render::read_image_bgr((dir.path / "text.png").string()).empty());
  const std::string png = render::encode_png(bgr);
  std::ofstream(dir.path / "cut.png", std::ios::binary) << png.substr(0, png.size() / 2);
  EXPECT_TRUE(render::read_image_bgr((dir.path / "cut.png").string()).empty());
  EXPECT_TRUE(render::read_image_bgr((dir.path / "none.jpg").string()).empty());
  int w = 0, h = 0;
  EXPECT_FALSE(render::read_image_dimensions((dir.path / "text.png").string(), &w, &h));
}

TEST(ImageIo, ReadsRealJpegsAsOpenCvDoes) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path data = testing::shared_dir() / "data";
  std::vector<fs::path> photos = {data / "total3d-demo/1/img.jpg", data / "total3d-demo/2/img.jpg"};
  for (const char* id : {"000001", "000002", "000003", "000004"})
    photos.push_back(data / "sunrgbd-samples/image" / (std::string(id) + ".jpg"));
  for (const fs::path& p : photos) {
    const cv::Mat want = cv::imread(p.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(want.empty()) << p;
    const cv::Mat got = render::read_image_bgr(p.string());
    ASSERT_EQ(got.size(), want.size()) << p;
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << p;
    const cv::Mat raw = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    int w = 0, h = 0;
    ASSERT_TRUE(render::read_image_dimensions(p.string(), &w, &h)) << p;
    EXPECT_EQ(w, raw.cols);
    EXPECT_EQ(h, raw.rows);
  }
}

// A JPEG's EXIF orientation turns it as OpenCV turns it, for each of the eight.
TEST(ImageIo, AppliesExifOrientationAsOpenCvDoes) {
  TempDir dir;
  cv::Mat img(24, 40, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(6 * x, 10 * y, x < 20 ? 255 : 0);
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", img, jpeg));
  for (int orientation = 1; orientation <= 8; ++orientation) {
    // APP1 "Exif" with a little-endian TIFF block of one entry: 0x0112 = orientation.
    const unsigned char app1[] = {0xFF, 0xE1, 0x00, 0x22, 'E', 'x', 'i', 'f', 0, 0, 'I', 'I', 0x2A, 0, 8, 0, 0, 0,
                                  1, 0, 0x12, 0x01, 3, 0, 1, 0, 0, 0,
                                  static_cast<unsigned char>(orientation), 0, 0, 0, 0, 0, 0, 0};
    std::string bytes(reinterpret_cast<const char*>(jpeg.data()), 2);
    bytes.append(reinterpret_cast<const char*>(app1), sizeof app1);
    bytes.append(reinterpret_cast<const char*>(jpeg.data()) + 2, jpeg.size() - 2);
    const std::string path = (dir.path / ("o" + std::to_string(orientation) + ".jpg")).string();
    std::ofstream(path, std::ios::binary) << bytes;
    const cv::Mat want = cv::imread(path, cv::IMREAD_COLOR);
    const cv::Mat got = render::read_image_bgr(path);
    ASSERT_EQ(got.size(), want.size()) << "orientation " << orientation;
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << "orientation " << orientation;
    EXPECT_EQ(got.cols, orientation >= 5 ? 24 : 40) << "orientation " << orientation;
  }
}

// Written PNGs decode, with OpenCV's reader, to the pixels given.
TEST(ImageIo, WrittenPngsReadBackExactly) {
  TempDir dir;
  cv::Mat bgr(31, 45, CV_8UC3), grey(31, 45, CV_8UC1), bgra(31, 45, CV_8UC4);
  cv::randu(bgr, 0, 256);
  cv::randu(grey, 0, 256);
  cv::randu(bgra, 0, 256);
  for (const cv::Mat& img : {bgr, grey, bgra}) {
    const std::string path = (dir.path / "w.png").string();
    std::ofstream(path, std::ios::binary) << render::encode_png(img);
    const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), img.type());
    EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0) << img.channels() << " channels";
  }
  EXPECT_THROW(render::encode_png(cv::Mat()), std::runtime_error);
  EXPECT_THROW(render::encode_png(cv::Mat(4, 4, CV_32FC1)), std::runtime_error);
}

TEST(Base64, MatchesRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(Render, RandomScenesAndAnEmptyOneRenderWithoutSurprises) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scene s = make_random_scene(12, 3, seed);
    const std::vector<OutputFile> files = render_outputs(inputs(&s));
    ASSERT_GE(files.size(), 5u);
    for (const OutputFile& f : files) EXPECT_GT(f.bytes.size(), 100u) << f.name;
  }
  Scene empty;
  empty.camera.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const std::vector<OutputFile> files = render_outputs(inputs(&empty));
  EXPECT_EQ(files.size(), 5u);
  const cv::Mat overlay = cv::imdecode(cv::Mat(1, static_cast<int>(files[0].bytes.size()), CV_8UC1,
                                               const_cast<char*>(files[0].bytes.data())),
                                       cv::IMREAD_COLOR);
  EXPECT_EQ(overlay.cols, 640);
  EXPECT_EQ(overlay.rows, 480);
}

// --- Tests that need the web tooling -------------------------------------------------

// Whether `make web-deps` has installed what a test needs; tests never install anything.
bool have_web_deps(const std::string& what, std::string* why) {
  const fs::path script = testing::source_dir() / "scripts" / "install-web-deps";
  std::string out;
  const int rc = run("'" + script.string() + "' --check " + what + " 2>&1", &out);
  if (rc != 0) *why = "skipping: " + out;
  return rc == 0;
}

TEST(WebTools, KhronosValidatorFindsNoErrors) {
  std::string why;
  if (!have_web_deps("npm", &why)) GTEST_SKIP() << why;
  TempDir dir;
  OfficeSceneOptions o;
  o.with_standing_person = true;
  const Scene office = make_office_scene(o);
  const Scene truth = perturb_scene(office, {});
  const Scene random = make_random_scene(20, 2, 5);
  const std::array<std::pair<const char*, std::string>, 2> cases = {
      {{"office.glb", scene_to_glb(office, {&truth})}, {"random.glb", scene_to_glb(random)}}};
  for (const auto& [name, bytes] : cases) {
    const fs::path file = dir.path / name;
    write_text_atomic(file.string(), bytes);
    std::string out;
    const fs::path validator = testing::source_dir() / "web" / "validate-gltf.js";
    const int rc = run("node '" + validator.string() + "' '" + file.string() + "' 2>&1", &out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_EQ(out.rfind("errors 0 warnings 0", 0), 0u) << name << ": " << out;
  }
}

TEST(WebTools, ViewerShowsTheSceneInHeadlessChromium) {
  std::string why;
  if (!have_web_deps("npm", &why)) GTEST_SKIP() << why;
  if (!have_web_deps("chromium", &why)) GTEST_SKIP() << why;
  TempDir dir;
  OfficeSceneOptions o;
  o.with_standing_person = true;
  write_scene_file((dir.path / "scene.json").string(), make_office_scene(o));
  const RenderReport r = render_to_folder(request(dir.path / "scene.json", dir.path / "out"));
  ASSERT_TRUE(fs::is_regular_file(dir.path / "out" / kThreeBundleName));
  const std::string page = "file://" + (dir.path / "out" / "viewer.html").string();
  // The flags keep Chromium off the network and its own profile; virtual time lets the
  // page's asynchronous glTF parse and first frame finish before the capture.
  const std::string chromium = "chromium --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
                               "--disable-background-networking --disable-component-update --disable-sync "
                               "--no-first-run --virtual-time-budget=15000 --user-data-dir=";
  std::string dom;
  ASSERT_EQ(run("timeout 120 " + chromium + "'" + (dir.path / "profile1").string() + "' --dump-dom '" + page +
                    "' 2>/dev/null",
                &dom),
            0);
  EXPECT_NE(dom.find("data-loaded=\"true\""), std::string::npos) << dom.substr(0, 3000);
  EXPECT_NE(dom.find("[loaded]"), std::string::npos);
  const fs::path shot = dir.path / "shot.png";
  ASSERT_EQ(run("timeout 120 " + chromium + "'" + (dir.path / "profile2").string() +
                "' --window-size=1000,700 --screenshot='" + shot.string() + "' '" + page + "' >/dev/null 2>&1"),
            0);
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty()) << "no screenshot";
  // Not blank: a good share of the pixels differ from the page's background, and some
  // carry the saturated colours of objects and people.
  const cv::Vec3b background(0xe8, 0xeb, 0xec);
  int differ = 0, coloured = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      if (colour_distance(p, cv::Scalar(background[0], background[1], background[2])) > 30) ++differ;
      if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60) ++coloured;
    }
  EXPECT_GT(differ, img.total() / 10) << shot;
  EXPECT_GT(coloured, 500) << shot;
  if (std::getenv("HOLISTIC_KEEP_TEST_OUTPUT")) std::printf("screenshot: %s\n", shot.c_str());
}

}  // namespace
}  // namespace holistic::render
