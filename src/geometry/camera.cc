#include "geometry/camera.h"

#include "geometry/rotation.h"

#include <cmath>

#include <Eigen/LU>

namespace holistic {
namespace {

// Box edges as corner index pairs, in the corner order of YawBox::corners().
constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                               {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

}  // namespace

Mat3 level_cam_from_world() {
  Mat3 a;
  a << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return a;
}

Mat3 cam_from_world_from_pitch_roll(double pitch_rad, double roll_rad) {
  // world_from_cam = Rx(p) Ry(r) A^T, so cam_from_world = A Ry(r)^T Rx(p)^T.
  return level_cam_from_world() * rot_y(roll_rad).transpose() * rot_x(pitch_rad).transpose();
}

void pitch_roll_from_cam_from_world(const Mat3& cam_from_world, double* pitch_rad,
                                    double* roll_rad) {
  // world_from_cam * A = Rx(p) Ry(r) = [[cr, 0, sr], [sp sr, cp, -sp cr], [-cp sr, sp, cp cr]].
  const Mat3 r = cam_from_world.transpose() * level_cam_from_world();
  if (pitch_rad) *pitch_rad = std::atan2(r(2, 1), r(1, 1));
  if (roll_rad) *roll_rad = std::atan2(r(0, 2), r(0, 0));
}

bool is_rotation(const Mat3& R, double tol) {
  const double ortho_err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  // Written so that NaN entries fail both comparisons.
  return ortho_err <= tol && std::abs(R.determinant() - 1.0) <= tol;
}

Vec3 Camera::ray_in_world(const Vec2& pixel) const {
  // Intrinsics are upper triangular, so a back substitution replaces the inverse.
  const Vec3 dir_cam = K.triangularView<Eigen::Upper>().solve(Vec3(pixel.x(), pixel.y(), 1.0));
  return (cam_from_world.transpose() * dir_cam).normalized();
}

bool intersect_ray_plane_z(const Vec3& origin, const Vec3& dir, double z_plane, Vec3* hit) {
  constexpr double kParallelEps = 1e-12;
  if (std::abs(dir.z()) < kParallelEps) return false;
  const double t = (z_plane - origin.z()) / dir.z();
  if (!(t > 0.0)) return false;
  *hit = origin + t * dir;
  return true;
}

void projected_hull(const YawBox& box, const Camera& camera, ConvexPolygon* hull,
                    double near_m) {
  hull->clear();
  const std::array<Vec3, 8> corners = box.corners();
  Vec3 pc[8];
  bool front[8];
  int n_front = 0;
  for (int i = 0; i < 8; ++i) {
    pc[i] = camera.to_cam(corners[i]);
    front[i] = pc[i].z() >= near_m;
    n_front += front[i];
  }
  if (n_front == 0) return;
  // At most 8 corners + 12 edge crossings, well under kMaxVertices.
  Vec2 pts[20];
  int n = 0;
  for (int i = 0; i < 8; ++i) {
    if (front[i]) pts[n++] = camera.project_cam(pc[i]);
  }
  if (n_front < 8) {
    for (const auto& e : kEdges) {
      const Vec3& a = pc[e[0]];
      const Vec3& b = pc[e[1]];
      if (front[e[0]] == front[e[1]]) continue;
      // One end is at or beyond near_m and the other strictly before it: b.z != a.z.
      const double t = (near_m - a.z()) / (b.z() - a.z());
      Vec3 p = a + t * (b - a);
      p.z() = near_m;
      pts[n++] = camera.project_cam(p);
    }
  }
  convex_hull(pts, n, hull);
}

}  // namespace holistic
