#include "render/lines.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "render/style.h"

namespace holistic::render {
namespace {

// The horizon of a camera: the image of the plane at infinity normal to gravity, the
// line l = K^-T up_cam, cut to the image; false when it misses the image.
bool horizon(const Camera& camera, int width, int height, Vec2* a, Vec2* b) {
  const Vec3 up_cam = camera.cam_from_world.col(2);
  const Vec3 l = camera.K.inverse().transpose() * up_cam;  // l . (u, v, 1) = 0
  if (std::abs(l.y()) < 1e-12) return false;
  // v = -(l.x u + l.z) / l.y at the image's left and right sides.
  *a = Vec2(0, -(l.z()) / l.y());
  *b = Vec2(width, -(l.x() * width + l.z()) / l.y());
  return std::max(a->y(), b->y()) >= 0 && std::min(a->y(), b->y()) <= height;
}

}  // namespace

std::vector<LineSegment> detect_line_segments(const cv::Mat& photo) {
  cv::Mat grey = photo;
  if (photo.channels() == 3) cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  else if (photo.channels() == 4) cv::cvtColor(photo, grey, cv::COLOR_BGRA2GRAY);
  // LSD's defaults (scale 0.8, its a contrario threshold) find a few hundred segments in
  // an indoor photo; the standard refinement splits lines bent by lens distortion.
  std::vector<cv::Vec4f> found;
  cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(grey, found);
  std::vector<LineSegment> segments;
  segments.reserve(found.size());
  for (const cv::Vec4f& l : found) segments.push_back({Vec2(l[0], l[1]), Vec2(l[2], l[3])});
  return segments;
}

std::optional<cv::Mat> render_lines(const Scene& scene, const cv::Mat& photo) {
  if (photo.empty() || !scene.image) return std::nullopt;
  if (photo.cols != scene.image->width || photo.rows != scene.image->height) return std::nullopt;
  const nlohmann::json* lines = nullptr;
  if (scene.meta.contains("init") && scene.meta["init"].contains("camera") &&
      scene.meta["init"]["camera"].contains("lines"))
    lines = &scene.meta["init"]["camera"]["lines"];
  if (!lines || !lines->is_object() || lines->value("found", false) != true) return std::nullopt;

  const std::vector<LineSegment> segments = detect_line_segments(photo);
  cv::Mat grey;
  cv::cvtColor(photo, grey, photo.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  const ManhattanFrame f = estimate_manhattan_frame(segments, scene.camera.K, photo.cols, photo.rows);

  // The photo faded, so the coloured lines read first.
  cv::Mat img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
  img.convertTo(img, -1, 0.55, 100);
  const double k = std::max(1.0, std::hypot(photo.cols, photo.rows) / 800.0);
  const int thin = std::max(1, static_cast<int>(std::lround(k))), thick = std::max(2, static_cast<int>(std::lround(2 * k)));
  const cv::Scalar colours[4] = {cv::Scalar(150, 150, 150), cv::Scalar(40, 40, 230), cv::Scalar(60, 180, 60),
                                 cv::Scalar(220, 120, 30)};
  for (size_t i = 0; i < segments.size(); ++i) {
    const int label = f.found ? f.assignment[i] : -1;
    draw_line(img, segments[i].a_px, segments[i].b_px, colours[label + 1], label < 0 ? thin : thick);
  }
  Vec2 a, b;
  if (horizon(scene.camera, photo.cols, photo.rows, &a, &b))
    draw_dashed_line(img, a, b, cv::Scalar(0, 215, 255), thick, 12.0 * k);
  char text[200];
  if (f.found)
    std::snprintf(text, sizeof text, "lines: pitch %.1f, roll %.1f, room yaw %.1f deg (%d vertical, %d + %d horizontal)",
                  f.pitch_rad * 180 / M_PI, f.roll_rad * 180 / M_PI, f.room_yaw_rad * 180 / M_PI, f.vertical_inliers,
                  f.horizontal_inliers[0], f.horizontal_inliers[1]);
  else
    std::snprintf(text, sizeof text, "lines: no frame (%s)", f.why.c_str());
  draw_label(img, text, cv::Point(6, 6), Rgb{30, 30, 30}, nullptr, 0.45 * k);
  double pitch = 0, roll = 0;
  pitch_roll_from_cam_from_world(scene.camera.cam_from_world, &pitch, &roll);
  std::snprintf(text, sizeof text, "camera (dashed horizon): pitch %.1f, roll %.1f deg", pitch * 180 / M_PI,
                roll * 180 / M_PI);
  draw_label(img, text, cv::Point(6, static_cast<int>(6 + 22 * k)), Rgb{30, 30, 30}, nullptr, 0.45 * k);
  return img;
}

}  // namespace holistic::render
