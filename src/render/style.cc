#include "render/style.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "scene/skeleton.h"

namespace holistic::render {
namespace {

Rgb from_hsv(double h, double s, double v) {
  const double i = std::floor(h * 6.0), f = h * 6.0 - i;
  const double p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  double r = v, g = t, b = p;
  switch (static_cast<int>(i) % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {static_cast<int>(std::lround(r * 255)), static_cast<int>(std::lround(g * 255)),
          static_cast<int>(std::lround(b * 255))};
}

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Liang-Barsky: clips a..b to the rectangle; false when nothing is left.
bool clip_to_rect(Vec2* a, Vec2* b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const Vec2 d = *b - *a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a->x() - x0, x1 - a->x(), a->y() - y0, y1 - a->y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Vec2 start = *a;
  *a = start + t0 * d;
  *b = start + t1 * d;
  return true;
}

// OpenCV draws in fixed point with this many fractional bits: sub-pixel accurate lines.
constexpr int kShift = 4;
constexpr double kOne = 1 << kShift;
cv::Point fixed(const Vec2& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * kOne)), static_cast<int>(std::lround(p.y() * kOne)));
}

// Clips to the image plus a margin wide enough for the thickest line.
bool clip_to_image(const cv::Mat& image, Vec2* a, Vec2* b) {
  if (!std::isfinite(a->x()) || !std::isfinite(a->y()) || !std::isfinite(b->x()) || !std::isfinite(b->y()))
    return false;
  const double m = 16;
  return clip_to_rect(a, b, -m, -m, image.cols + m, image.rows + m);
}

}  // namespace

std::array<double, 3> Rgb::linear() const {
  return {srgb_to_linear(r / 255.0), srgb_to_linear(g / 255.0), srgb_to_linear(b / 255.0)};
}

Rgb Rgb::scaled(double f) const {
  auto ch = [f](int c) {
    const double v = f <= 1 ? c * f : c + (255 - c) * std::min(1.0, f - 1);
    return std::clamp(static_cast<int>(std::lround(v)), 0, 255);
  };
  return {ch(r), ch(g), ch(b)};
}

Rgb category_colour(int category) {
  if (category < 0) return {170, 170, 170};
  const double h = std::fmod(0.03 + category * 0.6180339887, 1.0);
  // Yellow-greens read poorly on the light floor plan: darken them a little.
  const double v = (h > 0.12 && h < 0.45) ? 0.82 : 0.95;
  return from_hsv(h, 0.72, v);
}

Rgb human_colour(int index) {
  static constexpr Rgb kColours[] = {{255, 70, 190}, {60, 190, 255}, {255, 140, 40}, {170, 110, 255},
                                     {255, 90, 90},  {40, 220, 200}};
  return kColours[static_cast<unsigned>(index) % std::size(kColours)];
}

std::string display_label(const SceneObject& object) {
  std::string s = object.label.empty() ? object.id : object.label;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string object_caption(const SceneObject& o) {
  if (!o.label.empty() && o.id.rfind(o.label, 0) == 0) return o.id;
  return display_label(o) + " " + o.id;
}

std::string likely_actions(const SceneHuman& human) {
  std::vector<std::pair<double, std::string>> a;
  for (const auto& [name, p] : human.actions)
    if (p >= 0.5) a.emplace_back(p, name);
  std::sort(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::string s;
  for (const auto& [p, name] : a) s += (s.empty() ? "" : ", ") + name;
  return s;
}

const std::array<Bone, 16>& skeleton_bones() {
  static const std::array<Bone, 16> bones = [] {
    std::array<Bone, 16> b{};
    int n = 0;
    for (int j = 1; j < kNumJoints; ++j) {
      int side = 0;
      if (j == kRightHip || j == kRightKnee || j == kRightAnkle || j == kRightShoulder ||
          j == kRightElbow || j == kRightWrist)
        side = -1;
      if (j == kLeftHip || j == kLeftKnee || j == kLeftAnkle || j == kLeftShoulder || j == kLeftElbow ||
          j == kLeftWrist)
        side = 1;
      b[n++] = {kJointParent[j], j, side};
    }
    return b;
  }();
  return bones;
}

Vec3 interaction_anchor(const SceneHuman& h, const std::string& action, const Vec3& target) {
  const Joints3 j = h.pose->joints_in_world();
  if (action == "sit" || action == "sit_at") return j[kPelvis];
  const Vec3& l = j[kLeftWrist];
  const Vec3& r = j[kRightWrist];
  return (l - target).squaredNorm() < (r - target).squaredNorm() ? l : r;
}

cv::Size label_size(const std::string& text, double font_scale) {
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
  return cv::Size(ts.width + 6, ts.height + baseline + 6);
}

cv::Rect draw_label(cv::Mat& image, const std::string& text, cv::Point at, const Rgb& background,
                    std::vector<cv::Rect>* taken, double font_scale) {
  int baseline = 0;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Size ts = cv::getTextSize(text, font, font_scale, 1, &baseline);
  const int pad = 3;
  cv::Rect r(at.x, at.y, ts.width + 2 * pad, ts.height + baseline + 2 * pad);
  auto keep_inside = [&] {
    r.x = std::clamp(r.x, 0, std::max(0, image.cols - r.width));
    r.y = std::clamp(r.y, 0, std::max(0, image.rows - r.height));
  };
  keep_inside();
  if (taken) {
    // Step down (then up) past the labels already there; a few tries are plenty.
    for (int tries = 0; tries < 12; ++tries) {
      bool clash = false;
      for (const cv::Rect& t : *taken)
        if ((r & t).area() > 0) {
          r.y = t.y + t.height + 1;
          clash = true;
        }
      if (r.y + r.height > image.rows) r.y = std::max(0, at.y - (tries + 1) * r.height);
      keep_inside();
      if (!clash) break;
    }
    taken->push_back(r);
  }
  // Text colour by the background's luminance, so every category's label stays legible.
  const double luma = 0.299 * background.r + 0.587 * background.g + 0.114 * background.b;
  const cv::Scalar ink = luma > 150 ? cv::Scalar(20, 20, 20) : cv::Scalar(255, 255, 255);
  cv::rectangle(image, r, background.bgr(), cv::FILLED);
  cv::putText(image, text, cv::Point(r.x + pad, r.y + pad + ts.height), font, font_scale, ink, 1, cv::LINE_AA);
  return r;
}

void draw_line(cv::Mat& image, const Vec2& a0, const Vec2& b0, const cv::Scalar& colour, int thickness) {
  Vec2 a = a0, b = b0;
  if (!clip_to_image(image, &a, &b)) return;
  cv::line(image, fixed(a), fixed(b), colour, thickness, cv::LINE_AA, kShift);
}

void draw_dashed_line(cv::Mat& image, const Vec2& a0, const Vec2& b0, const cv::Scalar& colour,
                      int thickness, double dash_px) {
  Vec2 a = a0, b = b0;
  if (!clip_to_image(image, &a, &b)) return;
  const double len = (b - a).norm();
  if (len < 1e-9) return;
  const Vec2 dir = (b - a) / len;
  for (double s = 0; s < len; s += 2 * dash_px)
    cv::line(image, fixed(a + s * dir), fixed(a + std::min(len, s + dash_px) * dir), colour, thickness,
             cv::LINE_AA, kShift);
}

void draw_arrow(cv::Mat& image, const Vec2& from, const Vec2& to, const cv::Scalar& colour, int thickness) {
  const Vec2 d = to - from;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Vec2 u = d / len, n(-u.y(), u.x());
  const double head = std::min(12.0, 0.4 * len);
  draw_line(image, from, to, colour, thickness);
  draw_line(image, to, to - head * u + 0.5 * head * n, colour, thickness);
  draw_line(image, to, to - head * u - 0.5 * head * n, colour, thickness);
}

void blend_over(cv::Mat& image, const cv::Mat& layer, double alpha) {
  cv::addWeighted(image, 1.0 - alpha, layer, alpha, 0.0, image);
}

void fill_translucent(cv::Mat& image, const std::vector<cv::Point>& polygon, const cv::Scalar& colour, double alpha) {
  if (polygon.size() < 3) return;
  const cv::Rect box = cv::boundingRect(polygon) & cv::Rect(0, 0, image.cols, image.rows);
  if (box.empty()) return;
  cv::Mat roi = image(box);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> shifted;
  shifted.reserve(polygon.size());
  for (const cv::Point& p : polygon) shifted.emplace_back(p.x - box.x, p.y - box.y);
  cv::fillConvexPoly(layer, shifted, colour, cv::LINE_AA);
  cv::addWeighted(roi, 1.0 - alpha, layer, alpha, 0.0, roi);
}

}  // namespace holistic::render
