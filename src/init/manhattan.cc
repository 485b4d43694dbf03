#include "init/manhattan.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "geometry/camera.h"

namespace holistic {
namespace {

struct Seg {
  Vec3 normal;      // unit normal of the interpretation plane, camera frame
  double weight;    // length in pixels: long edges are the room's, short ones texture
  bool vertical;    // near the image's vertical: votes for gravity only
  int input_index;
};

// Epanechnikov kernel on the sine of a direction's angle to a segment's plane.
inline double kernel(double d, double s) {
  const double t = d / s;
  return t * t < 1.0 ? 1.0 - t * t : 0.0;
}

struct Directions {
  Vec3 up, h1, h2;  // camera frame
};

Directions directions(double pitch, double roll, double yaw) {
  const Mat3 c = cam_from_world_from_pitch_roll(pitch, roll);
  const Vec3 x = c.col(0), f = c.col(1);
  return {c.col(2), std::cos(yaw) * x + std::sin(yaw) * f, -std::sin(yaw) * x + std::cos(yaw) * f};
}

class Scorer {
 public:
  explicit Scorer(const std::vector<Seg>& segs) : segs_(segs) {}

  double vertical(const Vec3& up, double s) const {
    double t = 0;
    for (const Seg& g : segs_)
      if (g.vertical) t += g.weight * kernel(g.normal.dot(up), s);
    return t;
  }
  // Every segment counts once, for the direction it fits best: the image-vertical
  // split only steers the search for gravity (a floor edge running away from the camera
  // may look vertical in the image).
  double total(double pitch, double roll, double yaw, double s) const {
    const Directions d = directions(pitch, roll, yaw);
    double t = 0;
    for (const Seg& g : segs_)
      t += g.weight * std::max({kernel(g.normal.dot(d.up), s), kernel(g.normal.dot(d.h1), s),
                                kernel(g.normal.dot(d.h2), s)});
    return t;
  }

 private:
  const std::vector<Seg>& segs_;
};

// The direction (0 up, 1 h1, 2 h2) whose angle to the segment's plane is smallest,
// if below asin(s); -1 otherwise.
int nearest_direction(const Seg& g, const Directions& d, double s) {
  const double a[3] = {std::abs(g.normal.dot(d.up)), std::abs(g.normal.dot(d.h1)), std::abs(g.normal.dot(d.h2))};
  const int k = static_cast<int>(std::min_element(a, a + 3) - a);
  return a[k] < s ? k : -1;
}

struct Peak {
  double score, pitch, roll;
};

}  // namespace

bool ManhattanOptions::validate(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_length_fraction >= 0 && min_length_fraction < 1)) return fail("min_length_fraction must be in [0, 1)");
  if (!(max_segments > 0 && max_segments <= 100000)) return fail("max_segments must be in [1, 100000]");
  if (!(vertical_image_angle_rad > 0 && vertical_image_angle_rad < M_PI / 2))
    return fail("vertical_image_angle_rad must be in (0, pi/2)");
  if (!(pitch_min_rad < pitch_max_rad && pitch_min_rad >= -M_PI / 2 + 0.1 && pitch_max_rad <= M_PI / 2 - 0.1))
    return fail("pitch range must be increasing and within (-pi/2, pi/2) by 0.1");
  if (!(roll_max_rad > 0 && roll_max_rad < M_PI / 2)) return fail("roll_max_rad must be in (0, pi/2)");
  if (!(grid_step_rad >= 1e-3 && grid_step_rad <= 0.2)) return fail("grid_step_rad must be in [1e-3, 0.2]");
  if (!(peaks >= 1 && peaks <= 100)) return fail("peaks must be in [1, 100]");
  if (!(tolerance_rad > 0 && tolerance_rad < 0.2 && final_tolerance_rad > 0 && final_tolerance_rad <= tolerance_rad))
    return fail("tolerances must satisfy 0 < final_tolerance_rad <= tolerance_rad < 0.2");
  if (!(min_vertical_inliers >= 0 && min_horizontal_inliers >= 0)) return fail("inlier minima must be non-negative");
  if (!(angle_std_rad > 0 && angle_std_rad < 1)) return fail("angle_std_rad must be in (0, 1)");
  return true;
}

ManhattanFrame estimate_manhattan_frame(const std::vector<LineSegment>& segments, const Mat3& K,
                                        int image_width, int image_height, const ManhattanOptions& o) {
  ManhattanFrame out;
  out.assignment.assign(segments.size(), -1);
  const Mat3 K_inv = K.inverse();
  const double min_length = o.min_length_fraction * std::hypot(image_width, image_height);
  const double sin_vertical = std::sin(o.vertical_image_angle_rad);

  std::vector<Seg> segs;
  for (size_t i = 0; i < segments.size(); ++i) {
    const Vec2 d = segments[i].b_px - segments[i].a_px;
    const double length = d.norm();
    if (!(length >= min_length) || !std::isfinite(length) || length == 0) continue;
    const Vec3 p = K_inv * Vec3(segments[i].a_px.x(), segments[i].a_px.y(), 1.0);
    const Vec3 q = K_inv * Vec3(segments[i].b_px.x(), segments[i].b_px.y(), 1.0);
    const Vec3 n = p.cross(q);
    if (!(n.norm() > 0)) continue;
    // |dx| / length is the sine of the segment's angle to the image's vertical.
    segs.push_back({n.normalized(), length, std::abs(d.x()) / length < sin_vertical, static_cast<int>(i)});
  }
  if (static_cast<int>(segs.size()) > o.max_segments) {
    std::stable_sort(segs.begin(), segs.end(), [](const Seg& a, const Seg& b) { return a.weight > b.weight; });
    segs.resize(o.max_segments);
  }
  out.segments_used = static_cast<int>(segs.size());
  const Scorer score(segs);
  const double s_search = std::sin(o.tolerance_rad);

  // 1. The vertical over the (pitch, roll) grid; its local maxima are the hypotheses.
  const int n_pitch = static_cast<int>(std::floor((o.pitch_max_rad - o.pitch_min_rad) / o.grid_step_rad)) + 1;
  const int n_roll = 2 * static_cast<int>(std::floor(o.roll_max_rad / o.grid_step_rad)) + 1;
  const double roll_min = -o.grid_step_rad * (n_roll / 2);
  std::vector<double> grid(static_cast<size_t>(n_pitch) * n_roll);
  for (int i = 0; i < n_pitch; ++i)
    for (int j = 0; j < n_roll; ++j) {
      const double pitch = o.pitch_min_rad + i * o.grid_step_rad, roll = roll_min + j * o.grid_step_rad;
      grid[static_cast<size_t>(i) * n_roll + j] = score.vertical(directions(pitch, roll, 0).up, s_search);
    }
  std::vector<Peak> peaks;
  const int window = 4;  // cells: peaks closer than 2 degrees are one
  for (int i = 0; i < n_pitch; ++i)
    for (int j = 0; j < n_roll; ++j) {
      const double v = grid[static_cast<size_t>(i) * n_roll + j];
      bool is_max = v > 0;
      for (int di = -window; di <= window && is_max; ++di)
        for (int dj = -window; dj <= window; ++dj) {
          const int a = i + di, b = j + dj;
          if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= n_pitch || b >= n_roll) continue;
          const double w = grid[static_cast<size_t>(a) * n_roll + b];
          // Ties go to the earlier cell, so a flat top yields one peak.
          if (w > v || (w == v && (di < 0 || (di == 0 && dj < 0)))) {
            is_max = false;
            break;
          }
        }
      if (is_max) peaks.push_back({v, o.pitch_min_rad + i * o.grid_step_rad, roll_min + j * o.grid_step_rad});
    }
  if (peaks.empty()) {
    out.why = "no near-vertical segment meets a vertical direction in the search range";
    return out;
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.score > b.score; });
  if (static_cast<int>(peaks.size()) > o.peaks) peaks.resize(o.peaks);

  // 2. For each, the room yaw of the orthogonal horizontal pair; the best total wins.
  double best = -1, pitch = 0, roll = 0, yaw = 0;
  const double yaw_step = o.grid_step_rad / 2;
  for (const Peak& pk : peaks)
    for (double y = 0; y < M_PI / 2; y += yaw_step) {
      const double t = score.total(pk.pitch, pk.roll, y, s_search);
      if (t > best) best = t, pitch = pk.pitch, roll = pk.roll, yaw = y;
    }

  // 3. All three together, the tolerance tightening as the estimate improves.
  const double tolerances[3] = {o.tolerance_rad, 0.5 * (o.tolerance_rad + o.final_tolerance_rad), o.final_tolerance_rad};
  for (double tol : tolerances) {
    const double s = std::sin(tol);
    double current = score.total(pitch, roll, yaw, s);
    for (double step = o.grid_step_rad; step > 0.01 * M_PI / 180.0; step *= 0.5) {
      bool improved = true;
      while (improved) {
        improved = false;
        for (int d = 0; d < 6; ++d) {
          double p = pitch, r = roll, y = yaw;
          const double delta = (d % 2) ? -step : step;
          (d / 2 == 0 ? p : d / 2 == 1 ? r : y) += delta;
          const double t = score.total(p, r, y, s);
          if (t > current + 1e-9) current = t, pitch = p, roll = r, yaw = y, improved = true;
        }
      }
    }
  }

  // 4. Least squares on the segments within the final tolerance: the pattern search
  //    stalls in the narrow valleys where pitch and yaw trade off.
  {
    const double s = std::sin(o.final_tolerance_rad);
    const Directions d0 = directions(pitch, roll, yaw);
    std::vector<std::pair<int, int>> inliers;  // segment, direction
    for (size_t k = 0; k < segs.size(); ++k) {
      const int label = nearest_direction(segs[k], d0, s);
      if (label >= 0) inliers.push_back({static_cast<int>(k), label});
    }
    auto residuals = [&](const Eigen::Vector3d& x, Eigen::VectorXd* r) {
      const Directions d = directions(x[0], x[1], x[2]);
      r->resize(static_cast<Eigen::Index>(inliers.size()));
      for (size_t k = 0; k < inliers.size(); ++k) {
        const Seg& g = segs[inliers[k].first];
        const Vec3& dir = inliers[k].second == 0 ? d.up : inliers[k].second == 1 ? d.h1 : d.h2;
        (*r)[static_cast<Eigen::Index>(k)] = std::sqrt(g.weight) * g.normal.dot(dir);
      }
    };
    if (inliers.size() >= 3) {
      Eigen::Vector3d x(pitch, roll, yaw);
      Eigen::VectorXd r, rp, rm;
      residuals(x, &r);
      double cost = r.squaredNorm();
      for (int it = 0; it < 10; ++it) {
        Eigen::MatrixXd J(r.size(), 3);
        for (int c = 0; c < 3; ++c) {
          const double h = 1e-6;
          Eigen::Vector3d xp = x, xm = x;
          xp[c] += h;
          xm[c] -= h;
          residuals(xp, &rp);
          residuals(xm, &rm);
          J.col(c) = (rp - rm) / (2 * h);
        }
        const Eigen::Vector3d step = (J.transpose() * J + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(-J.transpose() * r);
        // Never further than the search's own tolerance: the least squares polish the
        // frame the search found, they do not choose another.
        if (!step.allFinite() || step.norm() > o.tolerance_rad) break;
        const Eigen::Vector3d xn = x + step;
        residuals(xn, &rp);
        const double cn = rp.squaredNorm();
        if (!(cn < cost)) break;
        x = xn;
        r = rp;
        const bool done = cost - cn < 1e-14 * (1 + cost);
        cost = cn;
        if (done) break;
      }
      pitch = x[0], roll = x[1], yaw = x[2];
    }
  }

  // The room's axes: yaw and yaw + pi/2 are one frame; report the one in [-pi/4, pi/4).
  int swap = 0;
  double room = std::remainder(yaw, M_PI / 2);
  if (room >= M_PI / 4) room -= M_PI / 2;
  if (std::abs(std::remainder(room - yaw, M_PI)) > 1e-9) swap = 1;  // h1 and h2 exchanged
  out.pitch_rad = pitch;
  out.roll_rad = roll;
  out.room_yaw_rad = room;

  const Directions d = directions(pitch, roll, yaw);
  const double s_in = std::sin(o.tolerance_rad);
  for (const Seg& g : segs) {
    int label = nearest_direction(g, d, s_in);
    if (label > 0 && swap) label = 3 - label;
    out.assignment[g.input_index] = label;
    if (label == 0) ++out.vertical_inliers;
    else if (label > 0) ++out.horizontal_inliers[label - 1];
  }
  if (out.vertical_inliers < o.min_vertical_inliers) {
    out.why = std::to_string(out.vertical_inliers) + " vertical segments agree (at least " +
              std::to_string(o.min_vertical_inliers) + " needed)";
    return out;
  }
  if (out.horizontal_inliers[0] + out.horizontal_inliers[1] < o.min_horizontal_inliers) {
    out.why = std::to_string(out.horizontal_inliers[0] + out.horizontal_inliers[1]) +
              " horizontal segments agree (at least " + std::to_string(o.min_horizontal_inliers) + " needed)";
    return out;
  }
  out.found = true;
  return out;
}

}  // namespace holistic
