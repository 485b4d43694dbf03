#include "geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace holistic {
namespace {

inline double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Twice the signed area; positive for counter-clockwise order in a y-up frame.
double signed_area2(const ConvexPolygon& p) {
  double s = 0.0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) {
    s += p.v[j].x() * p.v[i].y() - p.v[i].x() * p.v[j].y();
  }
  return s;
}

// Consecutive duplicates come from vertices lying exactly on a clip line; dropping them
// keeps later edges non-degenerate and the vertex count bounded.
inline void push_unique(ConvexPolygon* out, const Vec2& p) {
  if (out->n > 0 && out->v[out->n - 1] == p) return;
  out->push(p);
}

inline void finish(ConvexPolygon* out) {
  while (out->n > 1 && out->v[out->n - 1] == out->v[0]) --out->n;
  if (out->n < 3) out->n = 0;
}

// Keeps the part of `in` where side(p) >= 0. `side` must be affine in p, so the crossing
// point is found by linear interpolation. A crossing is only computed between a kept and a
// dropped vertex, so sp - sc is strictly non-zero: no division by zero, no NaN.
template <class Side>
void clip_half_plane(const ConvexPolygon& in, Side side, ConvexPolygon* out) {
  out->clear();
  if (in.n == 0) return;
  Vec2 prev = in.v[in.n - 1];
  double sp = side(prev);
  for (int i = 0; i < in.n; ++i) {
    const Vec2& cur = in.v[i];
    const double sc = side(cur);
    if (sc >= 0.0) {
      if (sp < 0.0) push_unique(out, prev + (sp / (sp - sc)) * (cur - prev));
      push_unique(out, cur);
    } else if (sp >= 0.0) {
      push_unique(out, prev + (sp / (sp - sc)) * (cur - prev));
    }
    prev = cur;
    sp = sc;
  }
}

// Copies only the n vertices in use: a whole ConvexPolygon is half a kilobyte, mostly
// unused capacity.
inline void copy_vertices(const ConvexPolygon& in, ConvexPolygon* out) {
  std::copy(in.v.begin(), in.v.begin() + in.n, out->v.begin());
  out->n = in.n;
}

// A copy with positive signed area (counter-clockwise in a y-up frame); returns twice its
// area. Polygons reach us in either winding (e.g. image polygons built in the y-down pixel
// frame, or footprints of boxes with a negative size), so the routines that rely on the
// orientation normalise their inputs instead of trusting the caller.
double ccw_copy(const ConvexPolygon& in, ConvexPolygon* out) {
  copy_vertices(in, out);
  const double a2 = signed_area2(in);
  if (a2 < 0.0) std::reverse(out->v.begin(), out->v.begin() + out->n);
  return std::abs(a2);
}

}  // namespace

void ConvexPolygon::overflow() {
  throw std::length_error("ConvexPolygon: more than " + std::to_string(kMaxVertices) + " vertices");
}

double polygon_area(const ConvexPolygon& poly) {
  if (poly.n < 3) return 0.0;
  return 0.5 * std::abs(signed_area2(poly));
}

void clip_convex(const ConvexPolygon& subject, const ConvexPolygon& clip, ConvexPolygon* out) {
  // Copies first, so that `out` may alias an input.
  ConvexPolygon c;
  const double clip_area2 = ccw_copy(clip, &c);
  ConvexPolygon bufs[2];
  ccw_copy(subject, &bufs[0]);
  out->clear();
  if (bufs[0].n < 3 || c.n < 3) return;
  // A flat clip polygon would give every point a zero side value, i.e. keep everything.
  if (clip_area2 == 0.0 || !std::isfinite(clip_area2)) return;
  int cur = 0;
  for (int i = 0, j = c.n - 1; i < c.n; j = i++) {
    const Vec2 a = c.v[j];
    const Vec2 b = c.v[i];
    if (a == b) continue;
    clip_half_plane(bufs[cur], [&](const Vec2& p) { return cross(a, b, p); }, &bufs[1 - cur]);
    cur = 1 - cur;
    if (bufs[cur].n < 3) return;
  }
  copy_vertices(bufs[cur], out);
  finish(out);
}

double convex_intersection_area(const ConvexPolygon& a, const ConvexPolygon& b) {
  ConvexPolygon out;
  clip_convex(a, b, &out);
  return polygon_area(out);
}

void convex_hull(const Vec2* points, int n, ConvexPolygon* out) {
  out->clear();
  if (points == nullptr || n <= 0) return;
  if (n > ConvexPolygon::kMaxVertices)
    throw std::length_error("convex_hull: " + std::to_string(n) + " points, more than the " +
                            std::to_string(ConvexPolygon::kMaxVertices) + " a polygon holds");
  std::array<Vec2, ConvexPolygon::kMaxVertices> p;
  std::copy(points, points + n, p.begin());
  const auto less = [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  std::sort(p.begin(), p.begin() + n, less);
  n = static_cast<int>(std::unique(p.begin(), p.begin() + n) - p.begin());
  if (n < 3) {
    for (int i = 0; i < n; ++i) out->push(p[i]);
    return;
  }
  // Popped points may reappear in the upper chain, so the stack can briefly exceed n.
  std::array<Vec2, 2 * ConvexPolygon::kMaxVertices + 1> h;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  // The last point repeats the first. All-collinear inputs leave the two extremes.
  for (int i = 0; i < k - 1; ++i) out->push(h[i]);
}

Rect2 bounding_rect(const ConvexPolygon& poly) {
  if (poly.empty()) return Rect2{};
  Rect2 r{poly.v[0].x(), poly.v[0].y(), poly.v[0].x(), poly.v[0].y()};
  for (int i = 1; i < poly.n; ++i) {
    r.x1 = std::min(r.x1, poly.v[i].x());
    r.y1 = std::min(r.y1, poly.v[i].y());
    r.x2 = std::max(r.x2, poly.v[i].x());
    r.y2 = std::max(r.y2, poly.v[i].y());
  }
  return r;
}

ConvexPolygon rect_polygon(const Rect2& r) {
  ConvexPolygon p;
  p.push(Vec2(r.x1, r.y1));
  p.push(Vec2(r.x2, r.y1));
  p.push(Vec2(r.x2, r.y2));
  p.push(Vec2(r.x1, r.y2));
  return p;
}

double iou_polygon_rect(const ConvexPolygon& poly, const Rect2& rect) {
  if (poly.empty() || !rect.valid()) return 0.0;
  const double poly_area = polygon_area(poly);
  if (poly_area <= 0.0) return 0.0;
  // Clipping against the four axis-aligned half-planes directly is cheaper than the
  // general clip, and since each side test ignores the winding, `poly` may be in either
  // orientation (no normalisation needed here).
  ConvexPolygon a, b;
  clip_half_plane(poly, [&](const Vec2& p) { return p.x() - rect.x1; }, &a);
  clip_half_plane(a, [&](const Vec2& p) { return rect.x2 - p.x(); }, &b);
  clip_half_plane(b, [&](const Vec2& p) { return p.y() - rect.y1; }, &a);
  clip_half_plane(a, [&](const Vec2& p) { return rect.y2 - p.y(); }, &b);
  const double inter = polygon_area(b);
  const double uni = poly_area + rect.area() - inter;
  return uni > 0.0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

}  // namespace holistic
