#include "geometry/box.h"

#include "geometry/trig.h"

#include <algorithm>
#include <cmath>

namespace holistic {
namespace {

// Below this |sin| or |cos| of the relative yaw the two footprints are treated as aligned
// rectangles, whose overlap is a product of interval overlaps (exact and much cheaper).
constexpr double kAlignedEps = 1e-12;

inline double interval_overlap(double c1, double h1, double c2, double h2) {
  return std::max(0.0, std::min(c1 + h1, c2 + h2) - std::max(c1 - h1, c2 - h2));
}

inline double z_overlap(const YawBox& a, const YawBox& b) {
  return std::max(0.0, std::min(a.top_z(), b.top_z()) - std::max(a.bottom_z(), b.bottom_z()));
}

}  // namespace

std::array<Vec3, 8> YawBox::corners() const {
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double lx[4] = {-hx, hx, hx, -hx};
  const double ly[4] = {-hy, -hy, hy, hy};
  std::array<Vec3, 8> out;
  for (int i = 0; i < 4; ++i) {
    const double x = center.x() + c * lx[i] - s * ly[i];
    const double y = center.y() + s * lx[i] + c * ly[i];
    out[i] = Vec3(x, y, bottom_z());
    out[i + 4] = Vec3(x, y, top_z());
  }
  return out;
}

ConvexPolygon YawBox::footprint() const {
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double lx[4] = {-hx, hx, hx, -hx};
  const double ly[4] = {-hy, -hy, hy, hy};
  ConvexPolygon p;
  for (int i = 0; i < 4; ++i) {
    p.push(Vec2(center.x() + c * lx[i] - s * ly[i], center.y() + s * lx[i] + c * ly[i]));
  }
  return p;
}

double YawBox::footprint_distance(const Vec3& point_in_world) const {
  const Vec3 d = point_in_world - center;
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double x = std::abs(c * d.x() + s * d.y()) - 0.5 * std::abs(size.x());
  const double y = std::abs(-s * d.x() + c * d.y()) - 0.5 * std::abs(size.y());
  return std::hypot(std::max(x, 0.0), std::max(y, 0.0));
}

bool YawBox::contains(const Vec3& point_in_world) const {
  // Absorbs rounding so that the box's own corners count as inside.
  constexpr double kTol = 1e-9;
  const Vec3 d = point_in_world - center;
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double lx = c * d.x() + s * d.y();
  const double ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= 0.5 * size.x() + kTol && std::abs(ly) <= 0.5 * size.y() + kTol &&
         std::abs(d.z()) <= 0.5 * size.z() + kTol;
}

namespace {

// A rectangle seen in the frame of another box (origin at that box's centre, x along its
// yaw): centre c and half-axis vectors u (along the rectangle's own x) and v (its y). The
// overlap routines below all reduce to "rectangle against the axis-aligned rectangle
// [-hx, hx] x [-hy, hy]", which needs no general polygon clip: one transform per call,
// extents from |u| + |v|, and only the container sides the rectangle actually crosses
// are clipped (usually none or one for a box in a room).
struct LocalRect {
  double cx, cy, ux, uy, vx, vy;
  double ex() const { return std::abs(ux) + std::abs(vx); }  // half extent along x
  double ey() const { return std::abs(uy) + std::abs(vy); }
};

// cos and sin of b.yaw - a.yaw from the memoised sin/cos of each yaw: the difference
// itself is a new angle for nearly every pair, which would miss the memo every time.
inline void relative_sincos(const YawBox& a, const YawBox& b, double* sa, double* ca, double* sr,
                            double* cr) {
  double sb, cb;
  cached_sincos(a.yaw, sa, ca);
  cached_sincos(b.yaw, &sb, &cb);
  *cr = cb * *ca + sb * *sa;
  *sr = sb * *ca - cb * *sa;
}

LocalRect in_frame_of(const YawBox& b, const YawBox& a, double sa, double ca, double sr, double cr) {
  const double dx = b.center.x() - a.center.x(), dy = b.center.y() - a.center.y();
  const double hx = 0.5 * b.size.x(), hy = 0.5 * b.size.y();
  return {ca * dx + sa * dy, -sa * dx + ca * dy, cr * hx, sr * hx, -sr * hy, cr * hy};
}

LocalRect in_frame_of(const YawBox& b, const YawBox& a) {
  double sa, ca, sr, cr;
  relative_sincos(a, b, &sa, &ca, &sr, &cr);
  return in_frame_of(b, a, sa, ca, sr, cr);
}

// Written as "not outside" so that NaN coordinates count as inside, as the corner test
// this replaces did.
inline bool rect_within(const LocalRect& r, double hx, double hy) {
  return !(std::abs(r.cx) + r.ex() > hx) && !(std::abs(r.cy) + r.ey() > hy);
}

// A polygon of at most kCap vertices as coordinate arrays (clipping a convex polygon by a
// half-plane adds at most one vertex: 4 + 4 clips = 8; the rest is headroom for rounding).
struct SmallPoly {
  static constexpr int kCap = 16;
  double x[kCap], y[kCap];
  int n = 0;
  void push(double px, double py) {
    if (n < kCap) {
      x[n] = px;
      y[n] = py;
      ++n;
    }
  }
};

// Keeps the part of `in` where sign * coordinate <= h (coordinate x for axis 0, y for 1):
// Sutherland-Hodgman against one axis-aligned line, crossings interpolated as in
// polygon.cc's clip_half_plane.
void clip_axis(const SmallPoly& in, int axis, double sign, double h, SmallPoly* out) {
  out->n = 0;
  if (in.n == 0) return;
  const double* coord = axis == 0 ? in.x : in.y;
  int p = in.n - 1;
  double sp = h - sign * coord[p];
  for (int i = 0; i < in.n; ++i) {
    const double sc = h - sign * coord[i];
    if ((sc >= 0.0) != (sp >= 0.0)) {
      const double t = sp / (sp - sc);
      out->push(in.x[p] + t * (in.x[i] - in.x[p]), in.y[p] + t * (in.y[i] - in.y[p]));
    }
    if (sc >= 0.0) out->push(in.x[i], in.y[i]);
    p = i;
    sp = sc;
  }
}

double small_poly_area(const SmallPoly& p) {
  if (p.n < 3) return 0.0;
  double s = 0.0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) s += p.x[j] * p.y[i] - p.x[i] * p.y[j];
  return 0.5 * std::abs(s);
}

// Area of the part of r inside [-hx, hx] x [-hy, hy] (hx, hy >= 0); `full_area` (r's own
// area) is returned as is when r lies wholly inside.
double area_within(const LocalRect& r, double hx, double hy, double full_area) {
  const double ex = r.ex(), ey = r.ey();
  if (!(r.cx - ex < hx && r.cx + ex > -hx && r.cy - ey < hy && r.cy + ey > -hy)) return 0.0;
  const bool right = r.cx + ex > hx, left = r.cx - ex < -hx;
  const bool top = r.cy + ey > hy, bottom = r.cy - ey < -hy;
  if (!(right || left || top || bottom)) return full_area;
  // Corners in the order of YawBox::footprint().
  SmallPoly a, b;
  a.push(r.cx - r.ux - r.vx, r.cy - r.uy - r.vy);
  a.push(r.cx + r.ux - r.vx, r.cy + r.uy - r.vy);
  a.push(r.cx + r.ux + r.vx, r.cy + r.uy + r.vy);
  a.push(r.cx - r.ux + r.vx, r.cy - r.uy + r.vy);
  SmallPoly* cur = &a;
  SmallPoly* next = &b;
  auto clip = [&](int axis, double sign, double h) {
    clip_axis(*cur, axis, sign, h, next);
    std::swap(cur, next);
  };
  if (right) clip(0, 1.0, hx);
  if (left) clip(0, -1.0, hx);
  if (top) clip(1, 1.0, hy);
  if (bottom) clip(1, -1.0, hy);
  return small_poly_area(*cur);
}

}  // namespace

double footprint_intersection_area(const YawBox& a, const YawBox& b) {
  const double dx = b.center.x() - a.center.x();
  const double dy = b.center.y() - a.center.y();
  // Bounding squares from half the L1 diagonals (no square roots): the cheap rejection
  // of the far pairs a collision query mostly meets.
  const double ra = 0.5 * (std::abs(a.size.x()) + std::abs(a.size.y()));
  const double rb = 0.5 * (std::abs(b.size.x()) + std::abs(b.size.y()));
  if (std::abs(dx) >= ra + rb || std::abs(dy) >= ra + rb) return 0.0;

  double sa, ca, sr, cr;
  relative_sincos(a, b, &sa, &ca, &sr, &cr);
  const bool parallel = std::abs(sr) <= kAlignedEps;
  if (parallel || std::abs(cr) <= kAlignedEps) {
    const double lx = ca * dx + sa * dy;  // b's centre in a's frame
    const double ly = -sa * dx + ca * dy;
    const double bx = 0.5 * (parallel ? b.size.x() : b.size.y());
    const double by = 0.5 * (parallel ? b.size.y() : b.size.x());
    return interval_overlap(0.0, 0.5 * a.size.x(), lx, bx) *
           interval_overlap(0.0, 0.5 * a.size.y(), ly, by);
  }
  const LocalRect r = in_frame_of(b, a, sa, ca, sr, cr);
  const double hax = 0.5 * std::abs(a.size.x()), hay = 0.5 * std::abs(a.size.y());
  // Separating axes of b (those of a are tested inside area_within): a's centre and
  // extents in b's frame.
  const double bx = -(cr * r.cx + sr * r.cy), by = -(-sr * r.cx + cr * r.cy);
  const double eax = std::abs(cr) * hax + std::abs(sr) * hay;
  const double eay = std::abs(sr) * hax + std::abs(cr) * hay;
  if (std::abs(bx) >= 0.5 * std::abs(b.size.x()) + eax || std::abs(by) >= 0.5 * std::abs(b.size.y()) + eay)
    return 0.0;
  return area_within(r, hax, hay, std::abs(b.size.x() * b.size.y()));
}

double intersection_volume(const YawBox& a, const YawBox& b) {
  // The z test is the cheapest rejection; the others are inside the footprint routine.
  const double dz = z_overlap(a, b);
  if (dz <= 0.0) return 0.0;
  return dz * footprint_intersection_area(a, b);
}

namespace {

// True when the footprint of `box` surely lies within [-hx, hx] x [-hy, hy] in the frame
// of `container`: its centre there, plus a reach that bounds the half extents
// in_frame_of's rectangle has along both axes (|u| + |v| <= |hx| + |hy| of the box, with
// a margin of 1e-12 for the rounding of the relative angle's sine and cosine, which may
// exceed 1 by a few ulps). Needs only the container's (memoised) angle, not the box's:
// when true, rect_within(in_frame_of(box, container), hx, hy) is true as well.
inline bool surely_within(const YawBox& box, const YawBox& container, double hx, double hy) {
  double sa, ca;
  cached_sincos(container.yaw, &sa, &ca);
  const double dx = box.center.x() - container.center.x(), dy = box.center.y() - container.center.y();
  const double reach = (std::abs(0.5 * box.size.x()) + std::abs(0.5 * box.size.y())) * (1.0 + 1e-12);
  return std::abs(ca * dx + sa * dy) + reach <= hx && std::abs(-sa * dx + ca * dy) + reach <= hy;
}

}  // namespace

double volume_outside(const YawBox& box, const YawBox& container) {
  const double hx = 0.5 * std::abs(container.size.x()), hy = 0.5 * std::abs(container.size.y());
  const bool z_within = box.bottom_z() >= container.bottom_z() && box.top_z() <= container.top_z();
  // A box well inside the room (the usual case), decided without turning it into the
  // room's frame; volume_outside_plain would say 0 as well.
  if (z_within && surely_within(box, container, hx, hy)) return 0.0;
  return volume_outside_plain(box, container);
}

NearestWall nearest_wall(const YawBox& box, const YawBox& room) {
  const ConvexPolygon fp = box.footprint();
  const double cy = std::cos(room.yaw), sy = std::sin(room.yaw);
  NearestWall best;
  double best_gap = INFINITY;
  for (int axis = 0; axis < 2; ++axis)
    for (double sign : {-1.0, 1.0}) {
      const Vec2 n = axis == 0 ? Vec2(cy, sy) * sign : Vec2(-sy, cy) * sign;
      const double wall = n.dot(room.center.head<2>()) + 0.5 * room.size[axis];
      double reach = -INFINITY;
      for (int k = 0; k < fp.n; ++k) reach = std::max(reach, n.dot(fp.v[k]));
      if (std::abs(wall - reach) < best_gap) {
        best_gap = std::abs(wall - reach);
        best = {n, wall, reach, axis};
      }
    }
  return best;
}

double volume_outside_plain(const YawBox& box, const YawBox& container) {
  const LocalRect r = in_frame_of(box, container);
  const double hx = 0.5 * std::abs(container.size.x()), hy = 0.5 * std::abs(container.size.y());
  const bool z_within = box.bottom_z() >= container.bottom_z() && box.top_z() <= container.top_z();
  // The common case of a box in the room, decided without clipping.
  if (z_within && rect_within(r, hx, hy)) return 0.0;
  const double dz = z_overlap(box, container);
  const double inside = dz > 0.0 ? dz * area_within(r, hx, hy, std::abs(box.size.x() * box.size.y())) : 0.0;
  return std::max(0.0, box.volume() - inside);
}

double xy_overlap_ratio(const YawBox& child, const YawBox& parent) {
  const double child_area = child.size.x() * child.size.y();
  if (!(child_area > 0.0)) return 0.0;
  const double hx = 0.5 * std::abs(parent.size.x()), hy = 0.5 * std::abs(parent.size.y());
  if (surely_within(child, parent, hx, hy)) return 1.0;  // as xy_overlap_ratio_plain says then
  return xy_overlap_ratio_plain(child, parent);
}

double xy_overlap_ratio_plain(const YawBox& child, const YawBox& parent) {
  const double child_area = child.size.x() * child.size.y();
  if (!(child_area > 0.0)) return 0.0;
  const LocalRect r = in_frame_of(child, parent);
  const double hx = 0.5 * std::abs(parent.size.x()), hy = 0.5 * std::abs(parent.size.y());
  if (rect_within(r, hx, hy)) return 1.0;
  return std::clamp(area_within(r, hx, hy, child_area) / child_area, 0.0, 1.0);
}

double iou3d(const YawBox& a, const YawBox& b) {
  const double inter = intersection_volume(a, b);
  const double uni = a.volume() + b.volume() - inter;
  return uni > 0.0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

}  // namespace holistic
