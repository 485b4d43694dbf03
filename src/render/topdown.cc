#include "render/topdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/style.h"
#include "scene/skeleton.h"

namespace holistic::render {
namespace {

constexpr int kHeaderPx = 34;   // title strip above the plan
constexpr int kMarginPx = 40;   // room for the metre labels
constexpr int kMinWidthPx = 820;
const cv::Scalar kPaper(238, 238, 236), kFloor(252, 252, 250), kGrid(208, 206, 204),
    kGridMinor(228, 227, 225), kInk(60, 60, 60);

struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(const Vec2& p) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return;
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  void add_box(const YawBox& b) {
    const ConvexPolygon f = b.footprint();
    for (int i = 0; i < f.n; ++i) add(f.v[i]);
  }
  void add_scene(const Scene& s) {
    if (s.layout) add_box(*s.layout);
    for (const SceneObject& o : s.objects)
      if (o.box3d) add_box(*o.box3d);
    for (const SceneHuman& h : s.humans)
      if (h.pose)
        for (const Vec3& j : h.pose->joints_in_world()) add(j.head<2>());
  }
};

std::vector<cv::Point> poly_px(const PlanMap& m, const ConvexPolygon& f) {
  std::vector<cv::Point> pts;
  for (int i = 0; i < f.n; ++i) {
    const Vec2 p = m.to_px(f.v[i]);
    pts.emplace_back(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  }
  return pts;
}

void outline(cv::Mat& img, const PlanMap& m, const ConvexPolygon& f, const cv::Scalar& c, int t, bool dashed) {
  for (int i = 0; i < f.n; ++i) {
    const Vec2 a = m.to_px(f.v[i]), b = m.to_px(f.v[(i + 1) % f.n]);
    if (dashed) draw_dashed_line(img, a, b, c, t, 6.0);
    else draw_line(img, a, b, c, t);
  }
}

void person(cv::Mat& img, const PlanMap& m, const HumanPose& pose, const Rgb& colour, bool dashed) {
  const Joints3 j = pose.joints_in_world();
  const int t = dashed ? 1 : 2;
  for (const Bone& b : skeleton_bones()) {
    const Vec2 p = m.to_px(j[b.parent].head<2>()), q = m.to_px(j[b.child].head<2>());
    const Rgb c = b.side > 0 ? colour.scaled(1.35) : b.side < 0 ? colour.scaled(0.7) : colour;
    if (dashed) draw_dashed_line(img, p, q, c.bgr(), t, 4.0);
    else draw_line(img, p, q, c.bgr(), t);
  }
  const Vec2 pelvis = m.to_px(j[kPelvis].head<2>());
  const Vec2 head = m.to_px(j[kHeadTop].head<2>());
  const Vec3 fwd = pose.forward();
  // The heading arrow is longer than the body is deep, so it shows past the skeleton.
  const Vec2 tip = m.to_px(j[kPelvis].head<2>() + 0.55 * pose.scale * fwd.head<2>());
  draw_arrow(img, pelvis, tip, colour.scaled(dashed ? 1.0 : 0.6).bgr(), t);
  if (!dashed) {
    const int r = std::max(4, m.px_per_m / 14);
    cv::circle(img, cv::Point(static_cast<int>(head.x()), static_cast<int>(head.y())), r, colour.bgr(),
               cv::FILLED, cv::LINE_AA);
    cv::circle(img, cv::Point(static_cast<int>(head.x()), static_cast<int>(head.y())), r,
               colour.scaled(0.5).bgr(), 1, cv::LINE_AA);
  }
}

std::string metres(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", v);
  return s;
}

}  // namespace

TopdownPicture render_topdown(const Scene& scene, const TopdownOptions& opt) {
  Extent e;
  e.add(Vec2(0, 0));  // the camera
  e.add(Vec2(0, 1));  // and a metre of what it sees, for a scene with nothing in it
  e.add_scene(scene);
  if (opt.truth) e.add_scene(*opt.truth);
  e.x0 -= 0.5, e.y0 -= 0.5, e.x1 += 0.5, e.y1 += 0.5;
  double w_m = e.x1 - e.x0;
  const double h_m = e.y1 - e.y0;

  PlanMap map;
  const double fit = opt.max_side_px / std::max(w_m, h_m);
  // Multiples of 5 px per metre keep the scale a round number people can read.
  map.px_per_m = std::clamp(static_cast<int>(std::floor(fit / 5.0)) * 5, 10, 200);
  // A narrow plan is widened so the header's title, legend and scale bar fit side by side.
  const double min_w_m = (kMinWidthPx - 2.0 * kMarginPx) / map.px_per_m;
  if (w_m < min_w_m) {
    e.x0 -= 0.5 * (min_w_m - w_m), e.x1 += 0.5 * (min_w_m - w_m);
    w_m = min_w_m;
  }
  const int plan_w = static_cast<int>(std::ceil(w_m * map.px_per_m));
  const int plan_h = static_cast<int>(std::ceil(h_m * map.px_per_m));
  const cv::Size size(plan_w + 2 * kMarginPx, plan_h + 2 * kMarginPx + kHeaderPx);
  map.origin_px = cv::Point(kMarginPx + static_cast<int>(std::lround(-e.x0 * map.px_per_m)),
                            kHeaderPx + kMarginPx + static_cast<int>(std::lround(e.y1 * map.px_per_m)));
  cv::Mat img(size, CV_8UC3, kPaper);
  const cv::Rect plan(kMarginPx, kHeaderPx + kMarginPx, plan_w, plan_h);

  if (scene.layout) cv::fillConvexPoly(img, poly_px(map, scene.layout->footprint()), kFloor, cv::LINE_AA);

  // Metre grid with labels on the left and bottom margins; half metres when there is room.
  const double px0 = plan.x, px1 = plan.x + plan.width, py0 = plan.y, py1 = plan.y + plan.height;
  const Vec2 lo = map.to_m(Vec2(px0, py1)), hi = map.to_m(Vec2(px1, py0));
  const double step = map.px_per_m >= 60 ? 0.5 : 1.0;
  for (double x = std::ceil(lo.x() / step) * step; x <= hi.x(); x += step) {
    const bool major = std::fabs(x - std::round(x)) < 1e-9;
    const double u = map.to_px(Vec2(x, 0)).x();
    cv::line(img, cv::Point(static_cast<int>(std::lround(u)), plan.y),
             cv::Point(static_cast<int>(std::lround(u)), plan.y + plan.height - 1), major ? kGrid : kGridMinor, 1);
    if (major)
      cv::putText(img, metres(x), cv::Point(static_cast<int>(u) - 6, plan.y + plan.height + 16),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(lo.y() / step) * step; y <= hi.y(); y += step) {
    const bool major = std::fabs(y - std::round(y)) < 1e-9;
    const double v = map.to_px(Vec2(0, y)).y();
    cv::line(img, cv::Point(plan.x, static_cast<int>(std::lround(v))),
             cv::Point(plan.x + plan.width - 1, static_cast<int>(std::lround(v))), major ? kGrid : kGridMinor, 1);
    if (major)
      cv::putText(img, metres(y), cv::Point(plan.x - 30, static_cast<int>(v) + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  kInk, 1, cv::LINE_AA);
  }
  cv::putText(img, "x (m)", cv::Point(plan.x + plan.width - 40, plan.y + plan.height + 32),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  cv::putText(img, "y (m)", cv::Point(4, plan.y - 8), cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);

  // The camera's field of view: the horizontal directions of the rays through the
  // picture's left and right edges (at the principal point's row), out past the plan.
  const Camera& cam = scene.camera;
  const double cy = cam.K(1, 2), width = 2 * cam.K(0, 2);
  const Vec3 rl = cam.ray_in_world(Vec2(0, cy)), rr = cam.ray_in_world(Vec2(width, cy));
  const Vec2 o = map.to_px(Vec2(0, 0));
  if (rl.head<2>().norm() > 1e-6 && rr.head<2>().norm() > 1e-6) {
    const double reach = std::hypot(w_m, h_m);
    const Vec2 a = map.to_px(reach * rl.head<2>().normalized()), b = map.to_px(reach * rr.head<2>().normalized());
    const auto clampi = [](double v) { return static_cast<int>(std::clamp(v, -1e5, 1e5)); };
    const std::vector<cv::Point> wedge = {cv::Point(clampi(o.x()), clampi(o.y())),
                                          cv::Point(clampi(a.x()), clampi(a.y())),
                                          cv::Point(clampi(b.x()), clampi(b.y()))};
    fill_translucent(img, wedge, cv::Scalar(120, 220, 250), 0.22);
    draw_dashed_line(img, o, a, cv::Scalar(40, 150, 200), 1, 6);
    draw_dashed_line(img, o, b, cv::Scalar(40, 150, 200), 1, 6);
  }

  if (scene.layout) outline(img, map, scene.layout->footprint(), kInk, 3, false);

  // Footprints low to high, so a laptop shows on its desk.
  std::vector<int> order;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].box3d) order.push_back(static_cast<int>(i));
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return scene.objects[a].box3d->top_z() < scene.objects[b].box3d->top_z(); });
  for (int i : order) {
    const SceneObject& ob = scene.objects[i];
    const Rgb c = category_colour(ob.category);
    const ConvexPolygon f = ob.box3d->footprint();
    fill_translucent(img, poly_px(map, f), c.bgr(), 0.5);
    outline(img, map, f, c.scaled(0.6).bgr(), 2, false);
  }

  if (opt.truth) {
    for (const SceneObject& ob : opt.truth->objects)
      if (ob.box3d) outline(img, map, ob.box3d->footprint(), kTruthColour.scaled(0.7).bgr(), 2, true);
    for (const SceneHuman& h : opt.truth->humans)
      if (h.pose) person(img, map, *h.pose, kTruthColour.scaled(0.7), true);
  }
  for (size_t i = 0; i < scene.humans.size(); ++i)
    if (scene.humans[i].pose) person(img, map, *scene.humans[i].pose, human_colour(static_cast<int>(i)), false);

  // The camera: a small triangle pointing along its heading.
  {
    const Vec3 f3 = cam.ray_in_world(Vec2(cam.K(0, 2), cy));
    Vec2 f = f3.head<2>().norm() > 1e-6 ? Vec2(f3.head<2>().normalized()) : Vec2(0, 1);
    const Vec2 n(-f.y(), f.x());
    const double s = 16.0 / map.px_per_m;  // a fixed size on screen, whatever the scale
    std::vector<cv::Point> tri;
    for (const Vec2& p : {Vec2(s * f), Vec2(-0.6 * s * f + 0.6 * s * n), Vec2(-0.6 * s * f - 0.6 * s * n)}) {
      const Vec2 q = map.to_px(p);
      tri.emplace_back(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    }
    cv::fillConvexPoly(img, tri, cv::Scalar(30, 30, 30), cv::LINE_AA);
  }

  // Labels after every shape, moved off each other.
  std::vector<cv::Rect> taken;
  for (int i : order) {
    const SceneObject& ob = scene.objects[i];
    const Vec2 c = map.to_px(ob.box3d->center.head<2>());
    const std::string text = object_caption(ob);
    const cv::Size ts = label_size(text, 0.42);
    draw_label(img, text, cv::Point(static_cast<int>(c.x()) - ts.width / 2, static_cast<int>(c.y()) - ts.height / 2),
               category_colour(ob.category).scaled(1.3), &taken, 0.42);
  }
  for (size_t i = 0; i < scene.humans.size(); ++i) {
    const SceneHuman& h = scene.humans[i];
    if (!h.pose) continue;
    const Vec2 p = map.to_px(h.pose->joint_in_world(kHeadTop).head<2>());
    draw_label(img, h.id, cv::Point(static_cast<int>(p.x()) + 8, static_cast<int>(p.y()) + 6),
               human_colour(static_cast<int>(i)), &taken, 0.42);
  }
  draw_label(img, "camera", cv::Point(static_cast<int>(o.x()) + 10, static_cast<int>(o.y()) + 4),
             Rgb{250, 250, 250}, &taken, 0.4);

  // Header: title, scale and, when comparing, the legend.
  cv::rectangle(img, cv::Rect(0, 0, size.width, kHeaderPx), cv::Scalar(62, 58, 54), cv::FILLED);
  const std::string head = (opt.title.empty() ? std::string("top-down") : opt.title) + "   grid 1 m";
  cv::putText(img, head, cv::Point(10, 22), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(245, 245, 245), 1, cv::LINE_AA);
  const int bar_x1 = size.width - 14, bar_x0 = bar_x1 - map.px_per_m;
  if (bar_x0 > 0) {
    cv::line(img, cv::Point(bar_x0, 24), cv::Point(bar_x1, 24), cv::Scalar(245, 245, 245), 2);
    cv::line(img, cv::Point(bar_x0, 19), cv::Point(bar_x0, 29), cv::Scalar(245, 245, 245), 2);
    cv::line(img, cv::Point(bar_x1, 19), cv::Point(bar_x1, 29), cv::Scalar(245, 245, 245), 2);
    cv::putText(img, "1 m", cv::Point(bar_x0 + map.px_per_m / 2 - 12, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(245, 245, 245), 1, cv::LINE_AA);
  }
  if (opt.truth) {
    const int x = std::max(10, bar_x0 - 250);
    cv::putText(img, "estimate: filled", cv::Point(x, 22), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(245, 245, 245), 1, cv::LINE_AA);
    cv::putText(img, "truth: dashed", cv::Point(x + 130, 22), cv::FONT_HERSHEY_SIMPLEX, 0.45, kTruthColour.bgr(), 1,
                cv::LINE_AA);
  }
  return {img, map};
}

}  // namespace holistic::render
